// Reads the replay document that `mloco replay --html` embeds in the page and turns the base64 frame
// block into per-frame pose arrays. Layout of one frame (float32, little-endian): for every body
// px py pz qx qy qz qw, then for every marker x y z.

export function readReplayData(doc) {
  const node = doc.getElementById('mloco-data');
  if (!node) throw new Error('the page holds no replay data (no #mloco-data element)');
  const data = JSON.parse(node.textContent);
  if (data.format !== 'mloco-replay') throw new Error('unknown replay data format: ' + data.format);
  const bytes = base64ToBytes(data.frames);
  const perFrame = data.bodies.length * 7 + data.markers.length * 3;
  const expected = data.times.length * perFrame * 4;
  if (bytes.length !== expected) {
    throw new Error(`frame data holds ${bytes.length} bytes, expected ${expected}`);
  }
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const values = new Float32Array(bytes.length / 4);
  for (let i = 0; i < values.length; i++) values[i] = view.getFloat32(4 * i, true);
  data.frameValues = values;
  data.perFrame = perFrame;
  return data;
}

function base64ToBytes(text) {
  const binary = atob(text);
  const bytes = new Uint8Array(binary.length);
  for (let i = 0; i < binary.length; i++) bytes[i] = binary.charCodeAt(i);
  return bytes;
}

// Index i of the last frame with times[i] <= t (0 before the first frame).
export function frameBefore(times, t) {
  let lo = 0;
  let hi = times.length - 1;
  if (t <= times[0]) return 0;
  if (t >= times[hi]) return hi;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (times[mid] <= t) lo = mid;
    else hi = mid;
  }
  return lo;
}

// The mode in force at time t ('' before the first entry).
export function modeAt(modes, t) {
  let mode = '';
  for (const m of modes) {
    if (m.time > t) break;
    mode = m.mode;
  }
  return mode;
}
