// Time series of the replay: the decoded logs and obstacle tracks, and their
// linear interpolation at a time t (clamped to the series).
import { f64, f32, u8, expectPoints } from './decode.js';

/** A run's log (FORMAT.md, runs[].log) as typed arrays. */
export function decodeLog(log, runName) {
  const name = (field) => `runs[${runName}].log.${field}`;
  const t = f64(log.t_s_f64, name('t_s_f64'));
  const count = t.length;
  if (count === 0) throw new Error(`apfsim: run ${runName} has an empty log`);
  if (log.count !== undefined && log.count !== count) {
    throw new Error(`apfsim: run ${runName}: log.count is ${log.count} but t_s_f64 has ${count} times`);
  }
  const p = expectPoints(f32(log.p_f32, name('p_f32')), count, name('p_f32'));
  const rpy = expectPoints(f32(log.rpy_f32, name('rpy_f32')), count, name('rpy_f32'));
  const ft = expectPoints(f32(log.f_t_f32, name('f_t_f32')), count, name('f_t_f32'));
  const ftNorm = f32(log.f_t_norm_f32, name('f_t_norm_f32'));
  const active = u8(log.apf_active_u8, name('apf_active_u8'));
  if (ftNorm.length !== count || active.length !== count) {
    throw new Error(`apfsim: run ${runName}: f_t_norm or apf_active does not have ${count} rows`);
  }
  return { count, t, p, rpy, ft, ftNorm, active, rateHz: log.rate_hz };
}

/**
 * Where t falls in the sorted times `ts`: rows i and j = i + 1 (or i === j at
 * the ends) and the weight w of row j, t clamped to [ts[0], ts[last]].
 */
export function bracket(ts, t) {
  const n = ts.length;
  if (n === 0) return null;
  if (!(t > ts[0])) return { i: 0, j: 0, w: 0 }; // also catches NaN
  if (t >= ts[n - 1]) return { i: n - 1, j: n - 1, w: 0 };
  let lo = 0;
  let hi = n - 1; // invariant: ts[lo] <= t < ts[hi]
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (ts[mid] <= t) lo = mid;
    else hi = mid;
  }
  const span = ts[hi] - ts[lo];
  return { i: lo, j: hi, w: span > 0 ? (t - ts[lo]) / span : 0 };
}

/** Component k of the 3-vector rows i, j of a flat array, interpolated (in double precision). */
export function lerp3(arr, b, out) {
  for (let k = 0; k < 3; k++) {
    const a = arr[3 * b.i + k];
    out[k] = a + (arr[3 * b.j + k] - a) * b.w;
  }
  return out;
}

/** Angles a to c (rad) interpolated the short way round, so yaw crossing +-pi does not spin. */
export function lerpAngle(a, c, w) {
  let d = c - a;
  d -= 2 * Math.PI * Math.round(d / (2 * Math.PI));
  return a + d * w;
}

/** Roll, pitch, yaw of rows i, j interpolated; each angle the short way round. */
export function lerpRpy(rpy, b, out) {
  for (let k = 0; k < 3; k++) out[k] = lerpAngle(rpy[3 * b.i + k], rpy[3 * b.j + k], b.w);
  return out;
}

/** The moving obstacles' tracks (FORMAT.md, scene.obstacle_tracks), or null. */
export function decodeTracks(tracks) {
  if (!tracks || !Array.isArray(tracks.tracks) || tracks.tracks.length === 0) return null;
  const t = f64(tracks.t_s_f64, 'obstacle_tracks.t_s_f64');
  if (t.length === 0) return null;
  return {
    t,
    tracks: tracks.tracks.map((tr) => ({
      obstacle: tr.obstacle,
      positions: expectPoints(f32(tr.positions_f32, `track ${tr.obstacle}`), t.length, `track ${tr.obstacle}`),
    })),
  };
}

/** The translation of a track at bracket b relative to its first sample: position(t) - position(0). */
export function trackOffset(positions, b, out) {
  lerp3(positions, b, out);
  for (let k = 0; k < 3; k++) out[k] -= positions[k];
  return out;
}

/** Spans [t0, t1] of consecutive rows where flags[i] is non-zero; each ends at the row that turns it off. */
export function activeSpans(t, flags) {
  const spans = [];
  let start = -1;
  for (let i = 0; i < flags.length; i++) {
    if (flags[i] && start < 0) start = i;
    if (!flags[i] && start >= 0) {
      spans.push([t[start], t[i]]);
      start = -1;
    }
  }
  if (start >= 0) spans.push([t[start], t[t.length - 1]]);
  return spans;
}
