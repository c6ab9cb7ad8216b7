#!/usr/bin/env node
// Browser test of the pages `apfsim view` writes (src/viewer/web/FORMAT.md):
// headless Chromium loads each page from file:// and checks it.
//
//   node tests/browser/viewer_test.mjs [--run RUN_DIR]... [--compare COMPARE_DIR]...
//        [--batch BATCH_DIR]... [--shots SHOT_DIR]
//
// Run pages (RUN_DIR/replay.html): no console errors or warnings, no failed or
// network requests; window.apfsimReplay.ready; duration() is the last t_s of
// log.csv; the 3D canvas is not blank; at three times seek(t) puts the vehicle
// within 1 cm of log.csv's position at t. Compare pages: the same for both runs
// (modified, conventional). Batch pages (BATCH_DIR/report.html): one table row
// per results.csv record, every link resolves to a file, a filter reduces the
// rows. Screenshots go to SHOT_DIR for a person to look at.
//
// Exit status: 0 all checks passed, 1 a check failed, 2 bad arguments,
// 77 skipped (no /usr/bin/chromium or no node_modules/puppeteer-core).
import { existsSync, mkdirSync, mkdtempSync, readdirSync, readFileSync, rmSync, statSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { basename, join, resolve } from 'node:path';
import { pathToFileURL } from 'node:url';
import { inflateSync } from 'node:zlib';

const CHROMIUM = process.env.APFSIM_CHROMIUM || '/usr/bin/chromium';
const READY_TIMEOUT_MS = 30000;
const TOTAL_TIMEOUT_MS = 115000;
const POSITION_TOLERANCE_M = 0.01;
const DURATION_TOLERANCE_S = 0.01;
const MAX_PAGE_BYTES = 5e6; // the issue's 5 MB, as ReplayPage.AHundredSecondCompareAtEveryBudgetCapFitsInFiveMegabytes
const VIEWPORT = { width: 1440, height: 900 };

// ------------------------------------------------------------ arguments

function parseArgs(argv) {
  const a = { run: [], compare: [], batch: [], shots: null };
  for (let i = 0; i < argv.length; i++) {
    const k = argv[i];
    const key = k.replace(/^--/, '');
    if (!['run', 'compare', 'batch', 'shots'].includes(key) || !k.startsWith('--') || i + 1 >= argv.length) {
      throw new Error(`unknown or incomplete argument ${k}`);
    }
    const v = resolve(argv[++i]);
    if (key === 'shots') a.shots = v;
    else a[key].push(v);
  }
  if (a.run.length + a.compare.length + a.batch.length === 0) throw new Error('give at least one of --run, --compare, --batch');
  return a;
}

// ---------------------------------------------------------------- checks

let passed = 0;
const failures = [];

function check(name, ok, detail = '') {
  if (ok) {
    passed++;
    console.log(`ok    ${name}${detail ? `: ${detail}` : ''}`);
  } else {
    failures.push(`${name}${detail ? `: ${detail}` : ''}`);
    console.log(`FAIL  ${name}${detail ? `: ${detail}` : ''}`);
  }
  return ok;
}

// ------------------------------------------------------------------- CSV

/** RFC 4180 records (quoted cells may hold commas, quotes and newlines). */
function parseCsv(text) {
  const records = [];
  let row = [];
  let cell = '';
  let quoted = false;
  for (let i = 0; i < text.length; i++) {
    const ch = text[i];
    if (quoted) {
      if (ch === '"' && text[i + 1] === '"') {
        cell += '"';
        i++;
      } else if (ch === '"') quoted = false;
      else cell += ch;
    } else if (ch === '"') quoted = true;
    else if (ch === ',') {
      row.push(cell);
      cell = '';
    } else if (ch === '\n' || ch === '\r') {
      if (ch === '\r' && text[i + 1] === '\n') i++;
      row.push(cell);
      records.push(row);
      row = [];
      cell = '';
    } else cell += ch;
  }
  if (cell !== '' || row.length) {
    row.push(cell);
    records.push(row);
  }
  return records.filter((r) => !(r.length === 1 && r[0] === ''));
}

/** log.csv's times and positions (the columns t_s, x_m, y_m, z_m). */
function readLog(path) {
  const [head, ...rows] = parseCsv(readFileSync(path, 'utf8'));
  const col = (n) => {
    const k = head.indexOf(n);
    if (k < 0) throw new Error(`${path} has no column ${n}`);
    return k;
  };
  const [ct, cx, cy, cz] = ['t_s', 'x_m', 'y_m', 'z_m'].map(col);
  return {
    t: rows.map((r) => Number(r[ct])),
    p: rows.map((r) => [Number(r[cx]), Number(r[cy]), Number(r[cz])]),
  };
}

/** The logged position at t: the row at t, or linear between the bracketing rows. */
function logPositionAt(log, t) {
  const { t: ts, p } = log;
  if (t <= ts[0]) return p[0];
  if (t >= ts[ts.length - 1]) return p[p.length - 1];
  let lo = 0;
  let hi = ts.length - 1;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (ts[mid] <= t) lo = mid;
    else hi = mid;
  }
  if (Math.abs(ts[lo] - t) < 1e-6) return p[lo];
  if (Math.abs(ts[hi] - t) < 1e-6) return p[hi];
  const w = (t - ts[lo]) / (ts[hi] - ts[lo]);
  return p[lo].map((v, k) => v + (p[hi][k] - v) * w);
}

const dist = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);

/** Three seek times inside the log, on 100 Hz rows but off the 20 Hz (and 10 Hz) sample points. */
function seekTimes(duration) {
  return [0.1, 0.45, 0.8].map((f) => {
    let cs = Math.round(f * duration * 100) + 3; // centiseconds
    if (cs % 5 === 0) cs += 1;
    return Math.min(duration, cs / 100);
  });
}

// ------------------------------------------------------------------- PNG

function paeth(a, b, c) {
  const pa = Math.abs(b - c);
  const pb = Math.abs(a - c);
  const pc = Math.abs(a + b - 2 * c);
  return pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
}

/** Decodes an 8-bit RGB or RGBA, non-interlaced PNG (what Chromium screenshots are) to RGB(A) rows. */
function decodePng(buf) {
  let off = 8;
  let w = 0;
  let h = 0;
  let colorType = 0;
  const idat = [];
  while (off < buf.length) {
    const len = buf.readUInt32BE(off);
    const type = buf.toString('ascii', off + 4, off + 8);
    const d = buf.subarray(off + 8, off + 8 + len);
    if (type === 'IHDR') {
      w = d.readUInt32BE(0);
      h = d.readUInt32BE(4);
      if (d[8] !== 8 || d[12] !== 0) throw new Error('PNG: only 8-bit non-interlaced images');
      colorType = d[9];
    } else if (type === 'IDAT') idat.push(d);
    off += 12 + len;
  }
  const bpp = colorType === 6 ? 4 : colorType === 2 ? 3 : 0;
  if (!bpp) throw new Error(`PNG: colour type ${colorType} not supported`);
  const stride = w * bpp;
  const raw = inflateSync(Buffer.concat(idat));
  const out = Buffer.alloc(h * stride);
  let prev = Buffer.alloc(stride);
  for (let y = 0; y < h; y++) {
    const filter = raw[y * (stride + 1)];
    const line = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    const cur = out.subarray(y * stride, (y + 1) * stride);
    for (let x = 0; x < stride; x++) {
      const a = x >= bpp ? cur[x - bpp] : 0;
      const b = prev[x];
      const c = x >= bpp ? prev[x - bpp] : 0;
      const pred = filter === 0 ? 0 : filter === 1 ? a : filter === 2 ? b : filter === 3 ? (a + b) >> 1 : paeth(a, b, c);
      cur[x] = (line[x] + pred) & 255;
    }
    prev = cur;
  }
  return { w, h, bpp, data: out };
}

/** Distinct colours and the fraction of pixels that are not the most common colour. */
function pixelStats(png) {
  const counts = new Map();
  const n = png.w * png.h;
  for (let i = 0; i < n; i++) {
    const o = i * png.bpp;
    const key = (png.data[o] << 16) | (png.data[o + 1] << 8) | png.data[o + 2];
    counts.set(key, (counts.get(key) || 0) + 1);
  }
  let top = 0;
  for (const c of counts.values()) top = Math.max(top, c);
  return { colors: counts.size, notDominant: n ? 1 - top / n : 0 };
}

// --------------------------------------------------------------- browser

/** Opens a page and records every console error or warning, page error, failed or network request. */
async function openPage(browser, file) {
  const page = await browser.newPage();
  page.setDefaultTimeout(READY_TIMEOUT_MS);
  const problems = [];
  page.on('console', (m) => {
    if (m.type() === 'error' || m.type() === 'warn' || m.type() === 'warning') problems.push(`console ${m.type()}: ${m.text()}`);
  });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('requestfailed', (r) => problems.push(`request failed: ${r.url().slice(0, 100)} ${r.failure()?.errorText || ''}`));
  page.on('request', (r) => {
    if (!/^(file|data|blob|about):/.test(r.url())) problems.push(`network request: ${r.url().slice(0, 100)}`);
  });
  await page.goto(pathToFileURL(file).href, { waitUntil: 'load', timeout: READY_TIMEOUT_MS });
  return { page, problems };
}

/** Waits for window[global].ready, giving up early when the page throws (it will then never be ready). */
async function waitReady(page, problems, global, label) {
  const early = problems.find((m) => m.startsWith('page error'));
  if (early) return check(`${label}: ${global}.ready`, false, `the page threw while loading: ${early}`);
  let onError;
  const thrown = new Promise((_, reject) => {
    onError = (e) => reject(new Error(`the page threw: ${e.message}`));
    page.on('pageerror', onError);
  });
  try {
    await Promise.race([
      page.waitForFunction(`window.${global} && window.${global}.ready === true`, { timeout: READY_TIMEOUT_MS }),
      thrown,
    ]);
    return check(`${label}: ${global}.ready`, true);
  } catch (e) {
    return check(`${label}: ${global}.ready`, false, e.message.split('\n')[0]);
  } finally {
    page.off('pageerror', onError);
    thrown.catch(() => {});
  }
}

function checkPageSize(file, label) {
  const bytes = statSync(file).size;
  check(`${label}: page size`, bytes <= MAX_PAGE_BYTES, `${(bytes / 1e6).toFixed(2)} MB (limit ${MAX_PAGE_BYTES / 1e6} MB)`);
}

async function checkCanvas(page, label, shot) {
  const rect = await page.evaluate(() => {
    const c = document.querySelector('canvas.gl') || document.querySelector('canvas');
    if (!c) return null;
    const r = c.getBoundingClientRect();
    return { x: r.left, y: r.top, width: r.width, height: r.height };
  });
  if (!check(`${label}: 3D canvas present`, rect && rect.width > 100 && rect.height > 100, rect ? `${Math.round(rect.width)}x${Math.round(rect.height)}` : 'none')) return;
  const png = decodePng(Buffer.from(await page.screenshot({ path: shot })));
  // The screenshot is of the viewport (CSS px = device px here); crop the canvas.
  const x0 = Math.max(0, Math.floor(rect.x));
  const y0 = Math.max(0, Math.floor(rect.y));
  const w = Math.min(png.w - x0, Math.floor(rect.width));
  const h = Math.min(png.h - y0, Math.floor(rect.height));
  const crop = { w, h, bpp: png.bpp, data: Buffer.alloc(w * h * png.bpp) };
  for (let y = 0; y < h; y++) png.data.copy(crop.data, y * w * png.bpp, ((y0 + y) * png.w + x0) * png.bpp, ((y0 + y) * png.w + x0 + w) * png.bpp);
  const s = pixelStats(crop);
  check(`${label}: canvas not blank`, s.colors > 40 && s.notDominant > 0.05,
    `${s.colors} colours, ${(100 * s.notDominant).toFixed(1)}% of pixels not the dominant colour (${shot})`);
}

const fmtP = (p) => `(${p.map((v) => v.toFixed(3)).join(', ')})`;

/**
 * The times of the scans a page keeps of RUN_DIR/clouds (scan_NNNNN.pcd, k at
 * k / rate): every (rate / 2)-th, as FORMAT.md's 2 Hz. The rate is read from
 * scenario.resolved.yaml's sensor section.
 */
function keptScanTimes(runDir) {
  const dir = join(runDir, 'clouds');
  if (!existsSync(dir)) return [];
  const yaml = readFileSync(join(runDir, 'scenario.resolved.yaml'), 'utf8');
  const m = /^sensor:\n(?:[ ]+.*\n)*?[ ]+rate_hz: ([0-9.eE+-]+)/m.exec(yaml);
  if (!m) throw new Error(`${runDir}/scenario.resolved.yaml: no sensor.rate_hz`);
  const rate = Number(m[1]);
  const every = Math.max(1, Math.round(rate / 2));
  return readdirSync(dir)
    .map((f) => /^scan_(\d{5})\.pcd$/.exec(f))
    .filter((x) => x && Number(x[1]) % every === 0)
    .map((x) => Number(x[1]) / rate)
    .sort((a, b) => a - b);
}

/** The kept scan time closest to t (the earlier on a tie). */
function nearestScanTime(times, t) {
  let best = times[0];
  for (const s of times) if (Math.abs(s - t) < Math.abs(best - t) - 1e-9) best = s;
  return best;
}

/** Seeks to three times and compares each run's vehicle with its log.csv. */
async function checkSeeks(page, label, logs, shotBase) {
  const duration = await page.evaluate(() => window.apfsimReplay.duration());
  for (const t of seekTimes(duration)) {
    const got = await page.evaluate((tt) => {
      const r = window.apfsimReplay;
      r.seek(tt);
      return { time: r.time(), pos: r.runs().map((_, i) => r.vehiclePosition(i)), scan: r.runs().map((_, i) => r.scanTime(i)) };
    }, t);
    check(`${label}: time() after seek(${t.toFixed(2)})`, Math.abs(got.time - t) < 1e-9, `${got.time}`);
    logs.forEach((log, i) => {
      if (log.scans.length > 0) {
        const want = nearestScanTime(log.scans, t);
        check(`${label}: ${log.name} scan shown at t = ${t.toFixed(2)} s`, got.scan[i] !== null && Math.abs(got.scan[i] - want) < 1e-9,
          `page ${got.scan[i]} s, the kept scan closest in time ${want} s`);
      }
      const want = logPositionAt(log.data, t);
      const e = dist(got.pos[i], want);
      check(`${label}: ${log.name} at t = ${t.toFixed(2)} s`, e <= POSITION_TOLERANCE_M,
        `page ${fmtP(got.pos[i])}, log.csv ${fmtP(want)}, error ${(100 * e).toFixed(2)} cm`);
    });
    await page.screenshot({ path: `${shotBase}_t${t.toFixed(2)}.png` });
  }
}

async function checkReplay(browser, dir, shots, kind) {
  const label = `${kind} ${basename(dir)}`;
  const file = join(dir, 'replay.html');
  if (!check(`${label}: replay.html exists`, existsSync(file), file)) return;
  checkPageSize(file, label);
  const names = kind === 'compare' ? ['modified', 'conventional'] : [null];
  const logs = names.map((n) => {
    const runDir = n ? join(dir, n) : dir;
    return { name: n || 'vehicle', data: readLog(join(runDir, 'log.csv')), scans: keptScanTimes(runDir) };
  });
  const { page, problems } = await openPage(browser, file);
  try {
    if (!(await waitReady(page, problems, 'apfsimReplay', label))) return;
    const info = await page.evaluate(() => ({ duration: window.apfsimReplay.duration(), runs: window.apfsimReplay.runs() }));
    const wantRuns = kind === 'compare' ? names : info.runs.slice(0, 1);
    check(`${label}: runs()`, JSON.stringify(info.runs) === JSON.stringify(wantRuns) && info.runs.length === names.length, JSON.stringify(info.runs));
    const lastT = Math.max(...logs.map((l) => l.data.t[l.data.t.length - 1]));
    check(`${label}: duration()`, Math.abs(info.duration - lastT) <= DURATION_TOLERANCE_S, `${info.duration} s, log.csv ends at ${lastT} s`);
    if (kind === 'compare') {
      const text = await page.evaluate(() => document.body.innerText);
      check(`${label}: both runs named on the page`, names.every((n) => text.includes(n)));
    }
    const base = join(shots, basename(dir));
    await checkCanvas(page, label, `${base}_initial.png`);
    await checkSeeks(page, label, logs, base);
  } finally {
    check(`${label}: no console errors or warnings, no failed or network requests`, problems.length === 0, problems.slice(0, 5).join(' | '));
    await page.close();
  }
}

async function checkBatch(browser, dir, shots) {
  const label = `batch ${basename(dir)}`;
  const file = join(dir, 'report.html');
  if (!check(`${label}: report.html exists`, existsSync(file), file)) return;
  const [head, ...records] = parseCsv(readFileSync(join(dir, 'results.csv'), 'utf8'));
  const { page, problems } = await openPage(browser, file);
  try {
    if (!(await waitReady(page, problems, 'apfsimReport', label))) return;
    const rows = await page.evaluate(() => window.apfsimReport.rows());
    check(`${label}: rows()`, rows === records.length, `${rows} shown, results.csv has ${records.length}`);
    const domRows = await page.evaluate(() => document.querySelectorAll('table.results tbody tr').length);
    check(`${label}: table rows`, domRows === records.length, `${domRows}`);

    const hrefs = await page.evaluate(() => [...document.querySelectorAll('table.results a')].map((a) => a.getAttribute('href')));
    const missing = hrefs.filter((h) => !existsSync(resolve(dir, h.split('/').map(decodeURIComponent).join('/'))));
    check(`${label}: links resolve`, missing.length === 0, `${hrefs.length} links${missing.length ? `, missing: ${missing.slice(0, 3).join(', ')}` : ''}`);
    const runDir = head.indexOf('run_dir');
    if (runDir >= 0) {
      const withReplay = records.filter((r) => existsSync(join(dir, r[runDir], 'replay.html'))).length;
      check(`${label}: a link for every run with a replay`, hrefs.length === withReplay, `${hrefs.length} links, ${withReplay} runs have replay.html`);
    }
    await page.screenshot({ path: join(shots, `${basename(dir)}_report.png`), fullPage: true });

    // A filter value that leaves fewer rows than all: the method filter first.
    let filtered = false;
    for (const name of ['method', 'scenario', 'status']) {
      const c = head.indexOf(name);
      if (c < 0) continue;
      const values = [...new Set(records.map((r) => r[c]))];
      const v = values.find((x) => records.filter((r) => r[c] === x).length < records.length);
      if (v === undefined) continue;
      await page.select(`#filter-${name}`, v);
      const n = await page.evaluate(() => window.apfsimReport.rows());
      const want = records.filter((r) => r[c] === v).length;
      check(`${label}: filter ${name} = ${v}`, n === want && n < records.length, `${n} of ${records.length} rows, results.csv has ${want}`);
      await page.screenshot({ path: join(shots, `${basename(dir)}_report_${name}.png`), fullPage: true });
      await page.select(`#filter-${name}`, '');
      filtered = true;
      break;
    }
    if (!filtered) console.log(`note  ${label}: every row has the same scenario, method and status; no filter to try`);
  } finally {
    check(`${label}: no console errors or warnings, no failed or network requests`, problems.length === 0, problems.slice(0, 5).join(' | '));
    await page.close();
  }
}

// ------------------------------------------------------------------ main

async function main() {
  let args;
  try {
    args = parseArgs(process.argv.slice(2));
  } catch (e) {
    console.error(`viewer_test: ${e.message}\nusage: node viewer_test.mjs [--run DIR]... [--compare DIR]... [--batch DIR]... [--shots DIR]`);
    return 2;
  }
  if (!existsSync(CHROMIUM)) {
    console.log(`viewer_test: skipped: no Chromium at ${CHROMIUM} (apt-get install chromium, or set APFSIM_CHROMIUM)`);
    return 77;
  }
  let puppeteer;
  try {
    puppeteer = (await import('puppeteer-core')).default;
  } catch (e) {
    console.log(`viewer_test: skipped: puppeteer-core is not installed (PUPPETEER_SKIP_DOWNLOAD=1 npm ci): ${e.message.split('\n')[0]}`);
    return 77;
  }
  const shots = args.shots || join(tmpdir(), 'apfsim-viewer-shots');
  mkdirSync(shots, { recursive: true });

  const profile = mkdtempSync(join(tmpdir(), 'apfsim-chromium-'));
  let browser = null;
  const cleanup = () => {
    try {
      browser?.process()?.kill('SIGKILL');
    } catch {
      /* already gone */
    }
    rmSync(profile, { recursive: true, force: true });
  };
  const watchdog = setTimeout(() => {
    console.log(`FAIL  the test took more than ${TOTAL_TIMEOUT_MS / 1000} s`);
    cleanup();
    process.exit(1);
  }, TOTAL_TIMEOUT_MS);
  try {
    browser = await puppeteer.launch({
      executablePath: CHROMIUM,
      headless: true,
      userDataDir: profile,
      defaultViewport: VIEWPORT,
      // WebGL through ANGLE on SwiftShader (CPU); "unsafe" silences the deprecation warning of
      // the automatic fallback. --disable-gpu would add "GPU stall due to ReadPixels" warnings.
      args: ['--no-sandbox', '--disable-component-update', '--disable-sync', '--disable-quic',
        '--disable-background-networking', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
    });
    for (const d of args.run) await checkReplay(browser, d, shots, 'run');
    for (const d of args.compare) await checkReplay(browser, d, shots, 'compare');
    for (const d of args.batch) await checkBatch(browser, d, shots);
  } catch (e) {
    check('viewer_test', false, e.stack || String(e));
  } finally {
    clearTimeout(watchdog);
    if (browser) await browser.close().catch(() => {});
    cleanup();
  }
  console.log(`viewer_test: screenshots in ${shots}`);
  if (failures.length) {
    console.log(`viewer_test: ${failures.length} of ${passed + failures.length} checks FAILED:\n  ${failures.join('\n  ')}`);
    return 1;
  }
  console.log(`viewer_test: ${passed} checks passed`);
  return 0;
}

process.exitCode = await main();
