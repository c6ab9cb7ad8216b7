// The force plot under the 3D view: for each run F_t x, F_t y and |F_t| over
// time, the switching threshold, the APF-active spans and a cursor at the
// current time. The curves are drawn once into an offscreen layer; moving
// the cursor only copies that layer and draws the cursor.
import { activeSpans } from './timeline.js';
import { cssFromRgb } from './scene.js';

const MARGIN = { left: 58, right: 14, top: 10, bottom: 26 };
const FONT = '11px system-ui, -apple-system, "Segoe UI", Roboto, sans-serif';
const AXIS = '#5b6470';
const GRID = '#e3e6ea';

/** A "nice" tick step (1, 2 or 5 times a power of ten) giving about `target` ticks over `range`. */
function niceStep(range, target) {
  const raw = range / Math.max(1, target);
  const p = Math.pow(10, Math.floor(Math.log10(raw)));
  const m = raw / p;
  return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
}

function fmtTick(v) {
  if (v === 0) return '0';
  const a = Math.abs(v);
  if (a >= 1e4 || a < 1e-3) return v.toExponential(0);
  return String(Number(v.toPrecision(4)));
}

/**
 * The y axis: linear, or symmetric-logarithmic (linear within +-c, logarithmic
 * outside) when the forces span far more than the threshold, so the threshold
 * stays visible next to forces a thousand times larger.
 */
class YScale {
  constructor(lo, hi, threshold, log) {
    this.log = log;
    this.c = threshold > 0 ? threshold : Math.max(Math.abs(lo), Math.abs(hi)) / 100 || 1;
    this.lo = this.f(lo);
    this.hi = this.f(hi);
    if (!(this.hi > this.lo)) {
      this.lo -= 1;
      this.hi += 1;
    }
    const pad = 0.05 * (this.hi - this.lo);
    this.lo -= pad;
    this.hi += pad;
    this.rawLo = lo;
    this.rawHi = hi;
  }

  f(v) {
    return this.log ? Math.sign(v) * Math.log10(1 + Math.abs(v) / this.c) : v;
  }

  /** The scaled value as a fraction 0 (bottom) .. 1 (top). */
  frac(v) {
    return (this.f(v) - this.lo) / (this.hi - this.lo);
  }

  ticks() {
    if (!this.log) {
      const step = niceStep(this.rawHi - this.rawLo || 1, 5);
      const out = [];
      for (let v = Math.ceil(this.rawLo / step) * step; v <= this.rawHi + 1e-9 * step; v += step) out.push(Math.abs(v) < 1e-12 ? 0 : v);
      return out;
    }
    const out = [0];
    const maxAbs = Math.max(Math.abs(this.rawLo), Math.abs(this.rawHi));
    for (let k = Math.ceil(Math.log10(this.c)); Math.pow(10, k) <= maxAbs * 1.0001; k++) {
      const v = Math.pow(10, k);
      if (v <= this.rawHi * 1.0001) out.push(v);
      if (-v >= this.rawLo * 1.0001) out.push(-v);
    }
    return out.sort((a, b) => a - b);
  }
}

export class ForcePlot {
  /**
   * @param container element the plot fills (its size comes from CSS)
   * @param runs [{name, rgb: [r,g,b], log}] with log from decodeLog
   * @param threshold f_threshold, drawn as a horizontal line
   * @param duration the time axis runs from 0 to duration
   * @param onSeek called with a time when the user clicks or drags on the plot
   */
  constructor(container, runs, threshold, duration, onSeek) {
    this.container = container;
    this.runs = runs.map((r) => ({ ...r, spans: activeSpans(r.log.t, r.log.active) }));
    this.threshold = threshold;
    this.duration = duration > 0 ? duration : 1;
    this.time = 0;
    this.canvas = document.createElement('canvas');
    this.canvas.className = 'force-canvas';
    this.layer = document.createElement('canvas');
    container.appendChild(this.canvas);
    this.useLog = this.defaultLog();
    this.installPointer(onSeek);
  }

  /** Symlog when |F_t| reaches more than 20 times the threshold. */
  defaultLog() {
    let max = 0;
    for (const r of this.runs) for (let i = 0; i < r.log.count; i++) max = Math.max(max, r.log.ftNorm[i]);
    return this.threshold > 0 && max > 20 * this.threshold;
  }

  setLog(on) {
    this.useLog = on;
    this.redraw();
  }

  installPointer(onSeek) {
    let dragging = false;
    const seekAt = (ev) => {
      const rect = this.canvas.getBoundingClientRect();
      const x = ev.clientX - rect.left;
      const w = rect.width - MARGIN.left - MARGIN.right;
      if (w <= 0) return;
      const t = Math.min(this.duration, Math.max(0, ((x - MARGIN.left) / w) * this.duration));
      onSeek(t);
    };
    this.canvas.addEventListener('pointerdown', (ev) => {
      dragging = true;
      this.canvas.setPointerCapture(ev.pointerId);
      seekAt(ev);
    });
    this.canvas.addEventListener('pointermove', (ev) => {
      if (dragging) seekAt(ev);
    });
    const stop = () => {
      dragging = false;
    };
    this.canvas.addEventListener('pointerup', stop);
    this.canvas.addEventListener('pointercancel', stop);
  }

  /** Re-measures the container and redraws everything (on load and on resize). */
  redraw() {
    const rect = this.container.getBoundingClientRect();
    const dpr = Math.min(window.devicePixelRatio || 1, 2);
    this.cssW = Math.max(100, Math.floor(rect.width));
    this.cssH = Math.max(60, Math.floor(rect.height));
    for (const c of [this.canvas, this.layer]) {
      c.width = Math.round(this.cssW * dpr);
      c.height = Math.round(this.cssH * dpr);
    }
    this.canvas.style.width = `${this.cssW}px`;
    this.canvas.style.height = `${this.cssH}px`;
    this.dpr = dpr;
    this.drawLayer();
    this.setTime(this.time);
  }

  plotBox() {
    return {
      x: MARGIN.left,
      y: MARGIN.top,
      w: this.cssW - MARGIN.left - MARGIN.right,
      h: this.cssH - MARGIN.top - MARGIN.bottom,
    };
  }

  xOf(t, box) {
    return box.x + (t / this.duration) * box.w;
  }

  drawLayer() {
    const ctx = this.layer.getContext('2d');
    ctx.setTransform(this.dpr, 0, 0, this.dpr, 0, 0);
    ctx.clearRect(0, 0, this.cssW, this.cssH);
    ctx.fillStyle = '#ffffff';
    ctx.fillRect(0, 0, this.cssW, this.cssH);
    const box = this.plotBox();
    if (box.w <= 10 || box.h <= 10) return;

    let lo = 0;
    let hi = this.threshold > 0 ? this.threshold : 1;
    for (const r of this.runs) {
      const { ft, ftNorm, count } = r.log;
      for (let i = 0; i < count; i++) {
        lo = Math.min(lo, ft[3 * i], ft[3 * i + 1]);
        hi = Math.max(hi, ftNorm[i], ft[3 * i], ft[3 * i + 1]);
      }
    }
    const ys = new YScale(lo, hi, this.threshold, this.useLog);
    this.yScale = ys;
    const yOf = (v) => box.y + box.h * (1 - ys.frac(v));

    this.drawSpans(ctx, box);
    this.drawAxes(ctx, box, ys, yOf);

    ctx.save();
    ctx.beginPath();
    ctx.rect(box.x, box.y, box.w, box.h);
    ctx.clip();
    if (this.threshold > 0) {
      ctx.strokeStyle = '#1d232b';
      ctx.lineWidth = 1;
      ctx.setLineDash([6, 4]);
      ctx.beginPath();
      ctx.moveTo(box.x, yOf(this.threshold));
      ctx.lineTo(box.x + box.w, yOf(this.threshold));
      ctx.stroke();
    }
    for (const r of this.runs) this.drawCurves(ctx, r, box, yOf);
    ctx.restore();
  }

  /** The APF-active spans: a light full-height band per run and a strip per run along the top. */
  drawSpans(ctx, box) {
    const strip = 4;
    this.runs.forEach((r, k) => {
      for (const [t0, t1] of r.spans) {
        const x0 = this.xOf(t0, box);
        const w = Math.max(1, this.xOf(t1, box) - x0);
        ctx.fillStyle = cssFromRgb(r.rgb, 0.82);
        ctx.globalAlpha = 0.55;
        ctx.fillRect(x0, box.y, w, box.h);
        ctx.globalAlpha = 1;
        ctx.fillStyle = cssFromRgb(r.rgb);
        ctx.fillRect(x0, box.y + k * (strip + 1), w, strip);
      }
    });
  }

  drawAxes(ctx, box, ys, yOf) {
    ctx.font = FONT;
    ctx.lineWidth = 1;
    ctx.setLineDash([]);
    // y ticks and horizontal grid
    ctx.textAlign = 'right';
    ctx.textBaseline = 'middle';
    for (const v of ys.ticks()) {
      const y = Math.round(yOf(v)) + 0.5;
      if (y < box.y - 0.5 || y > box.y + box.h + 0.5) continue;
      ctx.strokeStyle = v === 0 ? '#b9c0c9' : GRID;
      ctx.beginPath();
      ctx.moveTo(box.x, y);
      ctx.lineTo(box.x + box.w, y);
      ctx.stroke();
      ctx.fillStyle = AXIS;
      ctx.fillText(fmtTick(v), box.x - 6, y);
    }
    // x ticks
    ctx.textAlign = 'center';
    ctx.textBaseline = 'top';
    const step = niceStep(this.duration, Math.max(2, Math.floor(box.w / 80)));
    for (let t = 0; t <= this.duration + 1e-9; t += step) {
      const x = Math.round(this.xOf(t, box)) + 0.5;
      if (x > box.x + box.w - 34) break; // keep clear of the axis label "t (s)"
      ctx.strokeStyle = GRID;
      ctx.beginPath();
      ctx.moveTo(x, box.y);
      ctx.lineTo(x, box.y + box.h);
      ctx.stroke();
      ctx.fillStyle = AXIS;
      ctx.fillText(fmtTick(Number(t.toFixed(6))), x, box.y + box.h + 5);
    }
    ctx.textAlign = 'right';
    ctx.fillText('t (s)', box.x + box.w, box.y + box.h + 5 + 0);
    // frame and y label
    ctx.strokeStyle = '#aab2bc';
    ctx.strokeRect(box.x + 0.5, box.y + 0.5, box.w - 1, box.h - 1);
    ctx.save();
    ctx.translate(14, box.y + box.h / 2);
    ctx.rotate(-Math.PI / 2);
    ctx.textAlign = 'center';
    ctx.textBaseline = 'middle';
    ctx.fillStyle = AXIS;
    ctx.fillText(ys.log ? 'F_t (symlog)' : 'F_t', 0, 0);
    ctx.restore();
  }

  /** F_t x dashed, F_t y dotted, |F_t| solid and thicker, in the run's colour. */
  drawCurves(ctx, r, box, yOf) {
    const { t, ft, ftNorm, count } = r.log;
    const series = [
      { get: (i) => ft[3 * i], dash: [5, 3], width: 1.2, mix: 0.25 },
      { get: (i) => ft[3 * i + 1], dash: [1.5, 2.5], width: 1.4, mix: 0.25 },
      { get: (i) => ftNorm[i], dash: [], width: 2, mix: 0 },
    ];
    for (const s of series) {
      ctx.strokeStyle = cssFromRgb(r.rgb, s.mix);
      ctx.lineWidth = s.width;
      ctx.setLineDash(s.dash);
      ctx.beginPath();
      for (let i = 0; i < count; i++) {
        const x = this.xOf(t[i], box);
        const y = yOf(s.get(i));
        if (i === 0) ctx.moveTo(x, y);
        else ctx.lineTo(x, y);
      }
      ctx.stroke();
    }
    ctx.setLineDash([]);
  }

  /** Draws the cursor at time t over the cached layer. */
  setTime(t) {
    this.time = t;
    if (!this.cssW) return;
    const ctx = this.canvas.getContext('2d');
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.drawImage(this.layer, 0, 0);
    ctx.setTransform(this.dpr, 0, 0, this.dpr, 0, 0);
    const box = this.plotBox();
    const x = Math.round(this.xOf(Math.min(Math.max(t, 0), this.duration), box)) + 0.5;
    ctx.strokeStyle = '#111820';
    ctx.lineWidth = 1.5;
    ctx.setLineDash([]);
    ctx.beginPath();
    ctx.moveTo(x, box.y);
    ctx.lineTo(x, box.y + box.h);
    ctx.stroke();
  }
}
