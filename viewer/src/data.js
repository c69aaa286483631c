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

// Index of the mode in force at time t in the modes list (-1 before the first entry).
export function modeIndexAt(modes, t) {
  let index = -1;
  for (let i = 0; i < modes.length; i++) {
    if (modes[i].time > t) break;
    index = i;
  }
  return index;
}

// The robot's centre in every frame: the mean of its body origins, a mass-free stand-in for the
// centre of mass (the recording holds no masses). Returns x y z per frame.
export function robotCentres(data) {
  const n = data.times.length;
  const count = data.bodies.length;
  const centres = new Float64Array(3 * n);
  for (let f = 0; f < n; f++) {
    let x = 0;
    let y = 0;
    let z = 0;
    for (let b = 0; b < count; b++) {
      const o = f * data.perFrame + 7 * b;
      x += data.frameValues[o];
      y += data.frameValues[o + 1];
      z += data.frameValues[o + 2];
    }
    const k = Math.max(count, 1);
    centres[3 * f] = x / k;
    centres[3 * f + 1] = y / k;
    centres[3 * f + 2] = z / k;
  }
  return centres;
}
