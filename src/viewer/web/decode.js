// Decoding the page's embedded data (FORMAT.md, "Binary arrays"): base64
// strings of little-endian typed arrays, named by their suffix.

/** The data JSON of the page, from <script type="application/json" id="apfsim-data">. */
export function readPageData() {
  const el = document.getElementById('apfsim-data');
  if (!el) throw new Error('apfsim: the page has no #apfsim-data element');
  const data = JSON.parse(el.textContent);
  if (!data || typeof data.format !== 'string' || !data.format.startsWith('apfsim-replay/')) {
    throw new Error('apfsim: the embedded data is not apfsim-replay data');
  }
  return data;
}

function bytes(b64) {
  const bin = atob(b64);
  const out = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
  return out;
}

// Typed arrays read in the platform's byte order, which is little-endian on
// every platform a browser runs on; a big-endian one is refused rather than
// drawn as garbage.
const littleEndian = new Uint8Array(new Uint16Array([1]).buffer)[0] === 1;

function typed(b64, Type, name) {
  if (!b64) return new Type(0);
  if (!littleEndian) throw new Error('apfsim: a big-endian platform cannot read the page data');
  const u8 = bytes(b64);
  if (u8.length % Type.BYTES_PER_ELEMENT !== 0) {
    throw new Error(`apfsim: ${name || 'an array'} has ${u8.length} bytes, not a whole number of elements`);
  }
  // A fresh Uint8Array's buffer starts at offset 0, so it is aligned for any element size.
  return new Type(u8.buffer, 0, u8.length / Type.BYTES_PER_ELEMENT);
}

export const f64 = (b64, name) => typed(b64, Float64Array, name);
export const f32 = (b64, name) => typed(b64, Float32Array, name);
export const i16 = (b64, name) => typed(b64, Int16Array, name);
export const u8 = (b64, name) => typed(b64, Uint8Array, name);

/** Checks that a flat xyz array has `count` points (or any whole number of points when count is undefined). */
export function expectPoints(arr, count, name) {
  if (arr.length % 3 !== 0 || (count !== undefined && arr.length !== 3 * count)) {
    throw new Error(`apfsim: ${name} has ${arr.length} values, expected ${count === undefined ? 'a multiple of 3' : 3 * count}`);
  }
  return arr;
}
