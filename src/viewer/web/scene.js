// The three.js scene of a replay: ground and grid, obstacles, paths,
// waypoints, vehicles and LiDAR scans. Every position is local (relative to
// origin_W_m, FORMAT.md), z up.
import {
  BufferAttribute,
  BufferGeometry,
  CanvasTexture,
  Color,
  DoubleSide,
  Group,
  LineBasicMaterial,
  LineSegments,
  Mesh,
  MeshBasicMaterial,
  MeshLambertMaterial,
  Points,
  PointsMaterial,
  SphereGeometry,
  SRGBColorSpace,
  Vector2,
} from 'three';
import { Line2 } from 'three/addons/lines/Line2.js';
import { LineGeometry } from 'three/addons/lines/LineGeometry.js';
import { LineMaterial } from 'three/addons/lines/LineMaterial.js';
import { LineSegments2 } from 'three/addons/lines/LineSegments2.js';
import { LineSegmentsGeometry } from 'three/addons/lines/LineSegmentsGeometry.js';
import { f32, i16, expectPoints } from './decode.js';

/** Colours shared by the scene, the legend and the force plot (CSS hex, sRGB). */
export const PALETTE = {
  background: '#f2f4f7',
  ground: '#e8ebee',
  gridMinor: '#d3d8de',
  gridMajor: '#a9b1bc',
  planned: '#3c4450',
  apfActive: '#c21f9a', // magenta: apart from the runs' blue and orange and the red goal
  start: '#2e9e44',
  waypoint: '#f4f4f4',
  goal: '#e0262f',
  cloudDark: '#1b222b', // scans: the run's colour darkened toward this
};

/** A three Color from the data's [r, g, b] in 0..1 (sRGB, like CSS). */
export function colorFromRgb(rgb) {
  return new Color().setRGB(rgb[0], rgb[1], rgb[2], SRGBColorSpace);
}

/** The CSS form of the data's [r, g, b] colour, lightened toward white by `mix` (0..1). */
export function cssFromRgb(rgb, mix = 0) {
  const c = rgb.map((v) => Math.round(255 * (v + (1 - v) * mix)));
  return `rgb(${c[0]}, ${c[1]}, ${c[2]})`;
}

function lighten(color, mix) {
  return color.clone().lerp(new Color(1, 1, 1), mix);
}

// Every fat-line material, so that a resize can tell them the drawing size.
const lineMaterials = [];

function lineMaterial(params) {
  const m = new LineMaterial({ worldUnits: false, ...params });
  lineMaterials.push(m);
  return m;
}

/** Tells the fat lines the size of the canvas in CSS pixels (their width is in pixels). */
export function setLineResolution(width, height) {
  const r = new Vector2(width, height);
  for (const m of lineMaterials) m.resolution.copy(r);
}

/** A polyline of local points (flat xyz), or null when it has fewer than two points. */
function polyline(points, material) {
  if (points.length < 6) return null;
  const g = new LineGeometry();
  g.setPositions(points);
  const line = new Line2(g, material);
  if (material.dashed) line.computeLineDistances();
  return line;
}

// ---------------------------------------------------------------- ground

/** The ground plane z = 0 of the world frame (local z = -origin z) with its minor and major grid lines. */
export function buildGround(sceneData, groundZ) {
  const group = new Group();
  group.name = 'ground';
  const grid = sceneData.grid || {};
  const half = grid.half_extent_m > 0 ? grid.half_extent_m : 50;
  const [cx, cy] = grid.centre || [0, 0];
  const minor = grid.minor_m > 0 ? grid.minor_m : 1;
  const major = grid.major_m > 0 ? grid.major_m : 5 * minor;

  const plane = new BufferGeometry();
  const x0 = cx - half;
  const x1 = cx + half;
  const y0 = cy - half;
  const y1 = cy + half;
  plane.setAttribute('position', new BufferAttribute(new Float32Array([
    x0, y0, groundZ, x1, y0, groundZ, x1, y1, groundZ,
    x0, y0, groundZ, x1, y1, groundZ, x0, y1, groundZ,
  ]), 3));
  // Unlit, so the grid's colours sit on a known ground colour. The grid lines lie
  // in the plane: push the plane back in depth so they win.
  const planeMat = new MeshBasicMaterial({
    color: PALETTE.ground, side: DoubleSide, polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 2,
  });
  group.add(new Mesh(plane, planeMat));

  const minorXY = [];
  const majorXY = [];
  // Grid lines at whole multiples of the spacing (in the local frame), inside the square.
  const lines = Math.floor(half / minor);
  // One line per multiple v of the spacing in [lo, hi]; segment(v) gives its two ends.
  const addLines = (lo, hi, segment) => {
    for (let k = Math.ceil(lo / minor); k <= Math.floor(hi / minor); k++) {
      const v = k * minor;
      const isMajor = Math.abs(v / major - Math.round(v / major)) < 1e-6;
      (isMajor ? majorXY : minorXY).push(...segment(v));
    }
  };
  if (lines <= 2000) {
    addLines(x0, x1, (v) => [v, y0, groundZ, v, y1, groundZ]);
    addLines(y0, y1, (v) => [x0, v, groundZ, x1, v, groundZ]);
  }
  const segs = (xyz, color) => {
    const g = new BufferGeometry();
    g.setAttribute('position', new BufferAttribute(new Float32Array(xyz), 3));
    return new LineSegments(g, new LineBasicMaterial({ color }));
  };
  if (minorXY.length) group.add(segs(minorXY, PALETTE.gridMinor));
  if (majorXY.length) group.add(segs(majorXY, PALETTE.gridMajor));
  return group;
}

// ------------------------------------------------------------- obstacles

function triangleGeometry(tris, name) {
  if (tris.length % 9 !== 0) throw new Error(`apfsim: ${name} has ${tris.length} floats, not 9 per triangle`);
  const g = new BufferGeometry();
  g.setAttribute('position', new BufferAttribute(tris, 3));
  g.computeVertexNormals(); // non-indexed: one normal per face, flat shading
  return g;
}

/**
 * The obstacles, each a group (mesh + outline) that a moving obstacle's track
 * translates. Returns the group of all and a map from obstacle index to its group.
 */
export function buildObstacles(obstacles) {
  const group = new Group();
  group.name = 'obstacles';
  const byIndex = new Map();
  const bounds = [];
  for (const ob of obstacles || []) {
    const name = `obstacle ${ob.index}`;
    const tris = f32(ob.triangles_f32, name);
    if (tris.length === 0) continue;
    const color = colorFromRgb(ob.color || [0.6, 0.6, 0.62]);
    const g = triangleGeometry(tris, name);
    const og = new Group();
    og.name = name;
    // Polygon offset pushes the faces behind their own outline.
    og.add(new Mesh(g, new MeshLambertMaterial({
      color, polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1,
    })));
    const edges = f32(ob.edges_f32, `${name} edges`);
    if (edges.length >= 6) {
      const eg = new BufferGeometry();
      eg.setAttribute('position', new BufferAttribute(expectPoints(edges, undefined, `${name} edges`), 3));
      og.add(new LineSegments(eg, new LineBasicMaterial({ color: color.clone().multiplyScalar(0.45) })));
    }
    group.add(og);
    byIndex.set(ob.index, og);
    bounds.push(tris);
  }
  return { group, byIndex, bounds };
}

// ----------------------------------------------------------------- paths

/** The waypoints as spheres: the start green, the goal red and larger, the others white. */
export function buildWaypoints(waypoints, radius, groundZ) {
  const group = new Group();
  group.name = 'waypoints';
  const n = (waypoints || []).length;
  const drop = [];
  waypoints.forEach((w, i) => {
    const isStart = i === 0 && n > 1;
    const isGoal = i === n - 1;
    const color = isGoal ? PALETTE.goal : isStart ? PALETTE.start : PALETTE.waypoint;
    const r = isGoal ? radius * 1.5 : radius;
    const s = new Mesh(new SphereGeometry(r, 20, 14), new MeshLambertMaterial({ color }));
    s.position.set(w[0], w[1], w[2]);
    group.add(s);
    drop.push(w[0], w[1], w[2], w[0], w[1], groundZ);
  });
  // Drop lines to the ground give the height of each waypoint.
  if (drop.length) {
    const g = new BufferGeometry();
    g.setAttribute('position', new BufferAttribute(new Float32Array(drop), 3));
    group.add(new LineSegments(g, new LineBasicMaterial({ color: '#7d8591' })));
  }
  return group;
}

/** The first plan of every run, dashed dark grey (they coincide when the runs share a plan). */
export function buildPlanned(points, scale) {
  return polyline(points, lineMaterial({
    color: PALETTE.planned, linewidth: 1.6, dashed: true, dashSize: scale, gapSize: 0.6 * scale,
  }));
}

/** Later plans (mission.replan): dotted and light, in the run's colour. */
export function buildReplans(list, color, scale) {
  const group = new Group();
  group.name = 'replans';
  const mat = lineMaterial({
    color: lighten(color, 0.35), linewidth: 1.2, dashed: true, dashSize: 0.15 * scale, gapSize: 0.35 * scale,
  });
  list.forEach((b64, k) => {
    const line = polyline(expectPoints(f32(b64, `replan ${k}`), undefined, `replan ${k}`), mat);
    if (line) group.add(line);
  });
  return group;
}

/**
 * The flown path of a run: the whole path thin and light, the part flown by
 * the current time in the run's colour, and a red halo around the segments
 * flown while the APF was active. update(row) shows the path up to log row `row`.
 */
export class FlownPath {
  constructor(log, color) {
    this.group = new Group();
    this.group.name = 'flown path';
    this.ahead = polyline(log.p, lineMaterial({ color: lighten(color, 0.55), linewidth: 1.5 }));
    this.done = polyline(log.p, lineMaterial({ color, linewidth: 2.6 }));
    // Segment i runs from row i to row i + 1; it is APF-active when row i is.
    const seg = [];
    this.haloEnds = []; // the end row of each halo segment, ascending
    for (let i = 0; i + 1 < log.count; i++) {
      if (!log.active[i]) continue;
      for (let k = 0; k < 6; k++) seg.push(log.p[3 * i + k]);
      this.haloEnds.push(i + 1);
    }
    this.halo = null;
    if (seg.length) {
      const g = new LineSegmentsGeometry();
      g.setPositions(new Float32Array(seg));
      // Drawn after the opaque scene (so the ground does not cover it) and without writing
      // depth, then the run's own line on top of it.
      this.halo = new LineSegments2(g, lineMaterial({ color: PALETTE.apfActive, linewidth: 7, depthWrite: false }));
      this.halo.renderOrder = 1;
    }
    if (this.done) this.done.renderOrder = 2;
    for (const o of [this.ahead, this.halo, this.done]) if (o) this.group.add(o);
  }

  /** Shows the path flown up to log row `row` (and the fraction w of the next segment's start). */
  update(row) {
    if (this.done) this.done.geometry.instanceCount = Math.max(0, row);
    if (this.halo) {
      let n = 0;
      while (n < this.haloEnds.length && this.haloEnds[n] <= row) n++;
      this.halo.geometry.instanceCount = n;
    }
  }
}

// --------------------------------------------------------------- vehicle

/** The vehicle's body-frame mesh (or an octahedron of extent_m when there is none), tinted by the run's colour. */
export function buildVehicle(vehicleData, color) {
  let tris = f32(vehicleData && vehicleData.triangles_f32, 'vehicle.triangles_f32');
  if (tris.length === 0) {
    const e = 0.5 * ((vehicleData && vehicleData.extent_m) || 1);
    const v = [[e, 0, 0], [-e, 0, 0], [0, e, 0], [0, -e, 0], [0, 0, e / 3], [0, 0, -e / 3]];
    const faces = [[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]];
    tris = new Float32Array(faces.flatMap((f) => f.flatMap((k) => v[k])));
  }
  const mesh = new Mesh(triangleGeometry(tris, 'vehicle'), new MeshLambertMaterial({ color }));
  mesh.name = 'vehicle';
  mesh.add(vehicleMarker(color));
  return mesh;
}

let ringTexture = null;

/** A ring of constant screen size around the vehicle, drawn over everything: the vehicle is small in a large scene. */
function vehicleMarker(color) {
  if (!ringTexture) {
    const c = document.createElement('canvas');
    c.width = 64;
    c.height = 64;
    const ctx = c.getContext('2d');
    ctx.strokeStyle = '#ffffff';
    ctx.lineWidth = 7;
    ctx.beginPath();
    ctx.arc(32, 32, 26, 0, 2 * Math.PI);
    ctx.stroke();
    ringTexture = new CanvasTexture(c);
    ringTexture.colorSpace = SRGBColorSpace;
  }
  const g = new BufferGeometry();
  g.setAttribute('position', new BufferAttribute(new Float32Array(3), 3));
  const ring = new Points(g, new PointsMaterial({
    color, map: ringTexture, size: 26, sizeAttenuation: false, transparent: true, opacity: 0.9,
    depthTest: false, depthWrite: false,
  }));
  ring.renderOrder = 10;
  ring.name = 'vehicle marker';
  return ring;
}

/** A vertical line from the vehicle to the ground: move it with setDropLine. */
export function buildDropLine(color) {
  const g = new BufferGeometry();
  g.setAttribute('position', new BufferAttribute(new Float32Array(6), 3));
  const line = new LineSegments(g, new LineBasicMaterial({ color: lighten(color, 0.3) }));
  line.frustumCulled = false; // its bounds change every frame
  return line;
}

export function setDropLine(line, p, groundZ) {
  const a = line.geometry.attributes.position;
  a.setXYZ(0, p[0], p[1], p[2]);
  a.setXYZ(1, p[0], p[1], groundZ);
  a.needsUpdate = true;
}

// ---------------------------------------------------------------- clouds

/**
 * A run's LiDAR scans (FORMAT.md, runs[].clouds) as one Points object whose
 * buffer is refilled with the scan shown. Saved scans: the one closest in
 * time to t. The run's last scan only: always that one.
 */
export class CloudView {
  constructor(clouds, color) {
    this.source = (clouds && clouds.source) || 'none';
    this.note = (clouds && clouds.note) || '';
    this.scans = (clouds && Array.isArray(clouds.scans) ? clouds.scans : []).slice().sort((a, b) => a.t_s - b.t_s);
    this.decoded = new Map(); // scan index -> Int16Array, decoded when first shown
    this.shown = -2; // the scan in the buffer (-1: none)
    let max = 0;
    for (const s of this.scans) max = Math.max(max, Math.floor((s.points_i16 || '').length * 3 / 4 / 6));
    const g = new BufferGeometry();
    g.setAttribute('position', new BufferAttribute(new Float32Array(3 * Math.max(1, max)), 3));
    g.setDrawRange(0, 0);
    this.points = new Points(g, new PointsMaterial({
      color: color.clone().lerp(new Color(PALETTE.cloudDark), 0.55), size: 2, sizeAttenuation: false,
    }));
    this.points.frustumCulled = false; // the buffer's bounds change with the scan
    this.points.name = 'cloud';
  }

  get empty() {
    return this.scans.length === 0;
  }

  /** The scan in the buffer, or null. */
  shownScan() {
    return this.shown >= 0 ? this.scans[this.shown] : null;
  }

  /** The scan to show at time t, or -1. */
  indexAt(t) {
    if (this.scans.length === 0) return -1;
    if (this.source === 'last') return this.scans.length - 1;
    // The scan closest in time (the earlier one on a tie), as the issue asks;
    // the HUD names its time, which may be up to half a kept period away.
    let k = 0;
    for (let i = 1; i < this.scans.length; i++) {
      if (Math.abs(this.scans[i].t_s - t) < Math.abs(this.scans[k].t_s - t) - 1e-9) k = i;
    }
    return k;
  }

  /** Fills the buffer with the scan at time t; returns that scan (or null). */
  update(t) {
    const k = this.indexAt(t);
    if (k === this.shown) return k >= 0 ? this.scans[k] : null;
    this.shown = k;
    const g = this.points.geometry;
    if (k < 0) {
      g.setDrawRange(0, 0);
      return null;
    }
    const scan = this.scans[k];
    let cm = this.decoded.get(k);
    if (!cm) {
      cm = i16(scan.points_i16, `scan at ${scan.t_s} s`);
      expectPoints(cm, undefined, `scan at ${scan.t_s} s`);
      this.decoded.set(k, cm);
    }
    const pos = g.attributes.position;
    const o = scan.o || [0, 0, 0];
    for (let i = 0; i < cm.length; i += 3) {
      pos.array[i] = o[0] + 0.01 * cm[i];
      pos.array[i + 1] = o[1] + 0.01 * cm[i + 1];
      pos.array[i + 2] = o[2] + 0.01 * cm[i + 2];
    }
    pos.needsUpdate = true;
    g.setDrawRange(0, cm.length / 3);
    return scan;
  }
}
