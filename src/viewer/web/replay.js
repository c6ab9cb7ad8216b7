// The run and compare replay page (FORMAT.md): a three.js view of the scene
// and the flights, a time slider with play and speed, the force plot and the
// summary panel. Exposes window.apfsimReplay for the browser test.
//
// Rendering is on demand: a frame is drawn when the time or the camera
// changes, and the animation loop runs only while playing.
import {
  AmbientLight,
  Box3,
  Color,
  DirectionalLight,
  HemisphereLight,
  PerspectiveCamera,
  Scene,
  Vector3,
  WebGLRenderer,
} from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { readPageData, f32, expectPoints } from './decode.js';
import { bracket, decodeLog, decodeTracks, lerp3, lerpRpy, trackOffset } from './timeline.js';
import {
  CloudView,
  FlownPath,
  PALETTE,
  buildDropLine,
  buildGround,
  buildObstacles,
  buildPlanned,
  buildReplans,
  buildVehicle,
  buildWaypoints,
  colorFromRgb,
  setDropLine,
  setLineResolution,
} from './scene.js';
import { ForcePlot } from './force_plot.js';
import { NowTable, buildFacts, buildLayout, buildSummary, fill3dLegend, fillPlotLegend } from './panel.js';
import { el, formatValue, showFatal } from './ui.js';

const DEFAULT_COLORS = [[0.12, 0.42, 0.78], [0.9, 0.45, 0.1]];
const VIEW_ELEVATION_DEG = 35;
const VIEW_AZIMUTH_DEG = -25; // from -y, turned a little toward -x for depth

// ------------------------------------------------------------------ data

function decodeRun(r, k) {
  const name = r.name || `run ${k}`;
  const rgb = Array.isArray(r.color) && r.color.length === 3 ? r.color : DEFAULT_COLORS[k % 2];
  return {
    name,
    method: r.method || '',
    rgb,
    color: colorFromRgb(rgb),
    summary: r.summary || {},
    log: decodeLog(r.log || {}, name),
    planned: expectPoints(f32(r.planned_f32, `${name} planned_f32`), undefined, `${name} planned_f32`),
    replans: Array.isArray(r.replans) ? r.replans : [],
    clouds: r.clouds || { source: 'none', scans: [] },
    // the state at the current time, set by Replay.place
    pos: [0, 0, 0], // local
    rpy: [0, 0, 0],
    row: 0, // the log row at or before the current time
  };
}

/** The box around everything worth framing: paths, waypoints and obstacles (local). */
function sceneBounds(runs, waypoints, obstacleTris) {
  const box = new Box3();
  const v = new Vector3();
  const addFlat = (arr) => {
    for (let i = 0; i + 2 < arr.length; i += 3) box.expandByPoint(v.set(arr[i], arr[i + 1], arr[i + 2]));
  };
  for (const r of runs) {
    addFlat(r.log.p);
    addFlat(r.planned);
  }
  for (const w of waypoints) box.expandByPoint(v.set(w[0], w[1], w[2]));
  for (const tris of obstacleTris) addFlat(tris);
  if (box.isEmpty()) box.set(new Vector3(-5, -5, 0), new Vector3(5, 5, 2));
  return box;
}

/** A key telling plans apart cheaply: runs of a compare page usually share theirs. */
function planKey(p) {
  return `${p.length}:${Array.from(p.subarray(0, 6)).join(',')}:${Array.from(p.subarray(p.length - 3)).join(',')}`;
}

// ------------------------------------------------------------------ page

class Replay {
  constructor(data) {
    if (data.kind !== 'run' && data.kind !== 'compare') throw new Error(`apfsim: replay.js cannot show kind "${data.kind}"`);
    if (!Array.isArray(data.runs) || data.runs.length === 0) throw new Error('apfsim: the page has no runs');
    this.data = data;
    this.origin = (data.origin_W_m || [0, 0, 0]).map(Number);
    this.groundZ = -this.origin[2]; // the world's ground z = 0 in the local frame
    this.threshold = Number(data.f_threshold) || 0;
    this.runs = data.runs.map(decodeRun);
    this.duration = Math.max(...this.runs.map((r) => r.log.t[r.log.count - 1]));
    this.t = this.duration; // open on the whole flight
    this.playing = false;
    this.speed = 1;
    this.follow = false;
    this.lastFrameMs = 0;
    this.framePending = false;
    this.appliedSize = '';

    this.ui = buildLayout(data, this.runs);
    this.createView();
    this.buildContent();
    this.buildPanel();
    this.buildPlot();
    this.installEvents();
    this.resize();
    this.frameScene();
    this.pause();
    this.seek(this.t);
  }

  createView() {
    const renderer = new WebGLRenderer({ antialias: true });
    renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    renderer.domElement.className = 'gl';
    this.ui.view3d.prepend(renderer.domElement);
    const scene = new Scene();
    scene.background = new Color(PALETTE.background);
    const camera = new PerspectiveCamera(45, 1, 0.05, 5000);
    camera.up.set(0, 0, 1);
    scene.add(new HemisphereLight(0xffffff, 0x8a8f96, 1.6));
    scene.add(new AmbientLight(0xffffff, 0.35));
    const sun = new DirectionalLight(0xffffff, 1.6);
    sun.position.set(-0.45, -0.7, 1); // high, from the camera's side: the faces of a box get different shades
    scene.add(sun);
    const controls = new OrbitControls(camera, renderer.domElement);
    controls.screenSpacePanning = false; // pan parallel to the ground
    controls.zoomToCursor = true;
    controls.maxPolarAngle = Math.PI * 0.495; // stay above the ground
    controls.minDistance = 0.5;
    Object.assign(this, { renderer, scene, camera, controls });
  }

  buildContent() {
    const { scene, runs, data, groundZ } = this;
    const sceneData = data.scene || {};
    const waypoints = Array.isArray(sceneData.waypoints) ? sceneData.waypoints : [];
    if (sceneData.ground !== false) scene.add(buildGround(sceneData, groundZ));
    this.obstacles = buildObstacles(sceneData.obstacles);
    scene.add(this.obstacles.group);
    this.tracks = decodeTracks(sceneData.obstacle_tracks);
    this.moving = this.tracks ? this.tracks.tracks.filter((tr) => this.obstacles.byIndex.has(tr.obstacle)) : [];

    this.bounds = sceneBounds(runs, waypoints, this.obstacles.bounds);
    this.radius = Math.max(2, 0.5 * this.bounds.getSize(new Vector3()).length());
    const dash = Math.min(3, Math.max(0.3, this.radius / 40));
    scene.add(buildWaypoints(waypoints, Math.min(0.6, Math.max(0.2, this.radius / 120)), groundZ));

    const plans = new Set();
    for (const r of runs) {
      const key = planKey(r.planned);
      if (!plans.has(key)) {
        plans.add(key);
        const line = buildPlanned(r.planned, dash);
        if (line) scene.add(line);
      }
      scene.add(buildReplans(r.replans, r.color, dash));
      r.path = new FlownPath(r.log, r.color);
      r.vehicle = buildVehicle(data.vehicle, r.color);
      r.drop = buildDropLine(r.color);
      r.cloud = new CloudView(r.clouds, r.color);
      scene.add(r.path.group, r.vehicle, r.drop, r.cloud.points);
    }
    this.hasClouds = runs.some((r) => !r.cloud.empty);
    fill3dLegend(this.ui.legend3d, runs, runs.some((r) => r.replans.length > 0), this.hasClouds);
    this.ui.cloudBox.disabled = !this.hasClouds;
    if (!this.hasClouds) this.ui.cloudBox.checked = false;
  }

  buildPanel() {
    this.now = new NowTable(this.runs);
    this.ui.panel.append(
      el('h2', { text: 'Summary' }), buildSummary(this.runs),
      el('h2', { text: 'Now' }), this.now.table,
      el('h2', { text: 'Scene' }), buildFacts({
        origin: this.origin,
        threshold: this.threshold,
        obstacleCount: this.obstacles.byIndex.size,
        movingCount: this.moving.length,
        runs: this.runs,
      }),
    );
  }

  buildPlot() {
    this.plot = new ForcePlot(this.ui.plotArea, this.runs, this.threshold, this.duration, (t) => {
      this.pause();
      this.seek(t);
    });
    const toggle = el('button', { class: 'btn small', type: 'button', title: 'y axis: linear or symmetric-log' });
    const label = () => {
      toggle.textContent = this.plot.useLog ? 'y: symlog' : 'y: linear';
    };
    toggle.addEventListener('click', () => {
      this.plot.setLog(!this.plot.useLog);
      label();
    });
    label();
    this.plotValues = fillPlotLegend(this.ui.plotLegend, this.runs, this.threshold, toggle);
  }

  // --- camera and drawing

  /** An oblique, elevated view of the whole scene from -y. */
  frameScene() {
    const { camera, controls, radius } = this;
    const c = this.bounds.getCenter(new Vector3());
    const halfV = (camera.fov * Math.PI) / 360;
    const halfH = Math.atan(Math.tan(halfV) * camera.aspect);
    const dist = (0.8 * radius) / Math.sin(Math.min(halfV, halfH));
    const el = (VIEW_ELEVATION_DEG * Math.PI) / 180;
    const az = (VIEW_AZIMUTH_DEG * Math.PI) / 180;
    camera.position.set(c.x + dist * Math.cos(el) * Math.sin(az), c.y - dist * Math.cos(el) * Math.cos(az), c.z + dist * Math.sin(el));
    controls.target.copy(c);
    controls.maxDistance = 20 * radius + 200;
    controls.update();
  }

  /** Moves the camera with the (first) vehicle, keeping its offset from the target. */
  followVehicle() {
    const p = this.runs[0].pos;
    const d = new Vector3(p[0], p[1], p[2]).sub(this.controls.target);
    this.camera.position.add(d);
    this.controls.target.add(d);
    this.controls.update();
  }

  setFollow(on) {
    this.follow = on;
    this.ui.followBox.checked = on;
    this.controls.enablePan = !on;
    if (on) {
      // Close in on the vehicle when the camera is far out.
      const near = Math.max(12, 12 * ((this.data.vehicle && this.data.vehicle.extent_m) || 1));
      const off = this.camera.position.clone().sub(this.controls.target);
      if (off.length() > near) off.setLength(near);
      const p = this.runs[0].pos;
      this.controls.target.set(p[0], p[1], p[2]);
      this.camera.position.copy(this.controls.target).add(off);
      this.controls.update();
    }
  }

  renderNow() {
    // Near and far planes that follow the zoom keep depth precise both close up and far out.
    const d = this.camera.position.distanceTo(this.controls.target);
    this.camera.near = Math.min(1, Math.max(0.02, d * 0.002));
    this.camera.far = d + 30 * this.radius + 500;
    this.camera.updateProjectionMatrix();
    this.renderer.render(this.scene, this.camera);
  }

  requestRender() {
    if (this.framePending) return;
    this.framePending = true;
    requestAnimationFrame((ms) => this.frame(ms));
  }

  frame(ms) {
    this.framePending = false;
    if (this.playing) {
      const dt = this.lastFrameMs ? Math.min(0.25, (ms - this.lastFrameMs) / 1000) : 0;
      this.lastFrameMs = ms;
      let t = this.t + dt * this.speed;
      if (t >= this.duration) {
        t = this.duration;
        this.pause();
      }
      this.setTime(t);
      if (this.playing) this.requestRender();
    }
    this.renderNow();
  }

  /** Re-measures the view and the plot; returns whether their size changed. */
  resize() {
    const rect = this.ui.view3d.getBoundingClientRect();
    const w = Math.max(1, Math.floor(rect.width));
    const h = Math.max(1, Math.floor(rect.height));
    const p = this.ui.plotArea.getBoundingClientRect();
    const key = `${w}x${h}/${Math.floor(p.width)}x${Math.floor(p.height)}`;
    if (key === this.appliedSize) return false;
    this.appliedSize = key;
    this.renderer.setSize(w, h, true);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    setLineResolution(w, h);
    this.plot.redraw();
    return true;
  }

  // --- time

  /** Puts every vehicle, path, scan and moving obstacle where it is at time t. */
  place(t) {
    for (const r of this.runs) {
      const b = bracket(r.log.t, t);
      lerp3(r.log.p, b, r.pos);
      lerpRpy(r.log.rpy, b, r.rpy);
      r.row = b.i;
      r.vehicle.position.set(r.pos[0], r.pos[1], r.pos[2]);
      // R = Rz(yaw) Ry(pitch) Rx(roll), body to world: three's 'ZYX' order.
      r.vehicle.rotation.set(r.rpy[0], r.rpy[1], r.rpy[2], 'ZYX');
      setDropLine(r.drop, r.pos, this.groundZ);
      r.path.update(b.i);
      r.cloud.update(t);
      r.cloud.points.visible = this.ui.cloudBox.checked;
    }
    const off = [0, 0, 0];
    for (const tr of this.moving) {
      trackOffset(tr.positions, bracket(this.tracks.t, t), off);
      this.obstacles.byIndex.get(tr.obstacle).position.set(off[0], off[1], off[2]);
    }
    if (this.follow) this.followVehicle();
  }

  /** The slider, time readout, HUD, plot cursor and panel values at time t. */
  showTime(t) {
    const { ui } = this;
    ui.slider.value = String(t);
    ui.timeText.textContent = `${t.toFixed(2)} / ${this.duration.toFixed(2)} s`;
    const shown = this.runs.map((r) => r.cloud.shownScan()).find((s) => s);
    ui.hud.textContent = `t = ${t.toFixed(2)} s` + (shown && ui.cloudBox.checked ? `   \u00b7   scan at ${shown.t_s.toFixed(2)} s` : '');
    this.plot.setTime(t);
    this.now.update(t, this.origin);
    this.runs.forEach((r, k) => {
      this.plotValues[k].textContent = `|F_t| ${formatValue(r.log.ftNorm[r.row])}`;
    });
  }

  setTime(t) {
    this.t = Math.min(this.duration, Math.max(0, Number(t) || 0));
    this.place(this.t);
    this.showTime(this.t);
  }

  /** Moves to time t and renders at once (so a screenshot right after shows it). */
  seek(t) {
    this.setTime(t);
    this.renderNow();
  }

  play() {
    if (this.t >= this.duration - 1e-9) this.setTime(0);
    this.playing = true;
    this.lastFrameMs = 0;
    this.ui.playBtn.textContent = '\u275a\u275a';
    this.ui.playBtn.classList.add('on');
    this.requestRender();
  }

  pause() {
    this.playing = false;
    this.ui.playBtn.textContent = '\u25b6';
    this.ui.playBtn.classList.remove('on');
  }

  // --- events

  installEvents() {
    const { ui } = this;
    ui.slider.max = String(this.duration);
    ui.playBtn.addEventListener('click', () => (this.playing ? this.pause() : this.play()));
    ui.slider.addEventListener('input', () => {
      this.pause();
      this.seek(Number(ui.slider.value));
    });
    ui.speedSel.addEventListener('change', () => {
      this.speed = Number(ui.speedSel.value) || 1;
    });
    ui.followBox.addEventListener('change', () => {
      this.setFollow(ui.followBox.checked);
      this.seek(this.t);
    });
    ui.cloudBox.addEventListener('change', () => this.seek(this.t));
    ui.frameBtn.addEventListener('click', () => {
      this.setFollow(false);
      this.frameScene();
      this.seek(this.t);
    });
    this.controls.addEventListener('change', () => this.requestRender());
    window.addEventListener('keydown', (ev) => this.onKey(ev));
    const observer = new ResizeObserver(() => {
      if (this.resize()) this.seek(this.t);
    });
    observer.observe(ui.view3d);
    observer.observe(ui.plotArea);
  }

  onKey(ev) {
    const target = ev.target;
    if (target instanceof HTMLSelectElement || target instanceof HTMLButtonElement) return;
    if (ev.key === ' ') {
      ev.preventDefault();
      if (this.playing) this.pause();
      else this.play();
    } else if ((ev.key === 'ArrowLeft' || ev.key === 'ArrowRight') && !(target instanceof HTMLInputElement && target.type === 'range')) {
      // (the focused slider steps by itself)
      ev.preventDefault();
      this.pause();
      this.seek(this.t + (ev.key === 'ArrowLeft' ? -0.5 : 0.5));
    }
  }

  /** window.apfsimReplay (FORMAT.md); `ready` is set last. */
  api() {
    return {
      ready: false,
      seek: (t) => this.seek(t),
      duration: () => this.duration,
      time: () => this.t,
      runs: () => this.runs.map((r) => r.name),
      scanTime: (i = 0) => {
        const r = this.runs[i];
        if (!r) throw new RangeError(`apfsim: no run ${i} (the page has ${this.runs.length})`);
        const scan = r.cloud.shownScan();
        return scan ? scan.t_s : null;
      },
      vehiclePosition: (i = 0) => {
        const r = this.runs[i];
        if (!r) throw new RangeError(`apfsim: no run ${i} (the page has ${this.runs.length})`);
        return [r.pos[0] + this.origin[0], r.pos[1] + this.origin[1], r.pos[2] + this.origin[2]];
      },
    };
  }
}

try {
  const api = new Replay(readPageData()).api();
  window.apfsimReplay = api;
  api.ready = true;
} catch (err) {
  showFatal(err);
}
