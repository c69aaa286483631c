// The executed route on the ground: the robot's centre (see robotCentres) projected down onto the
// terrain under it and drawn TRACK_LIFT above it, coloured by the locomotion mode in force (the colours
// of the mode timeline). The whole route is a faint line; the part already travelled at the current
// time is a ribbon TRACK_WIDTH wide.
import * as THREE from 'three';
import { modeIndexAt } from './data.js';
import { PALETTE } from './scene.js';

export const TRACK_LIFT = 0.02; // [m] above the terrain
export const TRACK_WIDTH = 0.03; // [m]
const TRACK_STEP = 0.02; // [m] horizontal distance between the track's points

// Height of the top of a box (centre c, size s, Rz(yaw) Ry(pitch)) above (x, y), or -Infinity.
function boxTop(b, x, y) {
  const cy = Math.cos(b.yaw);
  const sy = Math.sin(b.yaw);
  const u = cy * (x - b.center[0]) + sy * (y - b.center[1]);
  const v = -sy * (x - b.center[0]) + cy * (y - b.center[1]);
  const pitch = b.pitch ?? 0;
  const cp = Math.cos(pitch);
  const sp = Math.sin(pitch);
  if (cp < 1e-6) return -Infinity;
  // The top face: the plane n . q = size_z / 2 with n = Ry(pitch) e_z = (sin p, 0, cos p).
  const w = (b.size[2] / 2 - u * sp) / cp;
  const along = u * cp - w * sp;
  if (Math.abs(along) > b.size[0] / 2 || Math.abs(v) > b.size[1] / 2) return -Infinity;
  return b.center[2] + w;
}

// Height of a heightfield at (x, y) on the triangles scene.js draws, or -Infinity outside it.
function heightfieldAt(h, x, y) {
  const gx = (x - h.origin[0]) / h.cell;
  const gy = (y - h.origin[1]) / h.cell;
  if (gx < 0 || gy < 0 || gx > h.nx - 1 || gy > h.ny - 1) return -Infinity;
  const ix = Math.min(Math.floor(gx), h.nx - 2);
  const iy = Math.min(Math.floor(gy), h.ny - 2);
  const fx = gx - ix;
  const fy = gy - iy;
  const at = (i, j) => h.heights[(iy + j) * h.nx + ix + i];
  // Triangles (00, 10, 01) and (10, 11, 01).
  if (fx + fy <= 1) return at(0, 0) + fx * (at(1, 0) - at(0, 0)) + fy * (at(0, 1) - at(0, 0));
  return at(1, 1) + (1 - fx) * (at(0, 1) - at(1, 1)) + (1 - fy) * (at(1, 0) - at(1, 1));
}

// The highest walkable surface under (x, y): the ground, heightfields, and boxes other than walls.
export function terrainHeight(scene, x, y) {
  let z = scene.ground.enabled ? scene.ground.height : -Infinity;
  for (const h of scene.heightfields) z = Math.max(z, heightfieldAt(h, x, y));
  for (const b of scene.boxes) if (b.kind !== 'wall') z = Math.max(z, boxTop(b, x, y));
  return z;
}

// Frames at which the track gets a point: the first, then each one TRACK_STEP from the last kept
// point horizontally, and the last.
function trackFrames(centres, n) {
  const frames = [0];
  let lx = centres[0];
  let ly = centres[1];
  for (let f = 1; f < n; f++) {
    const x = centres[3 * f];
    const y = centres[3 * f + 1];
    if (Math.hypot(x - lx, y - ly) < TRACK_STEP && f + 1 < n) continue;
    frames.push(f);
    lx = x;
    ly = y;
  }
  return frames;
}

// The track's points: x y z per point, z on the terrain (or, with no terrain under it, under the
// robot's lowest body origin) plus TRACK_LIFT; and the mode index of each point.
function trackPoints(data, centres, frames) {
  const points = new Float32Array(3 * frames.length);
  const modes = new Int32Array(frames.length);
  frames.forEach((f, k) => {
    const x = centres[3 * f];
    const y = centres[3 * f + 1];
    let z = terrainHeight(data.scene, x, y);
    if (!Number.isFinite(z)) {
      z = Infinity;
      for (let b = 0; b < data.bodies.length; b++) z = Math.min(z, data.frameValues[f * data.perFrame + 7 * b + 2]);
    }
    points.set([x, y, z + TRACK_LIFT], 3 * k);
    modes[k] = modeIndexAt(data.modes, data.times[f]);
  });
  return { points, modes };
}

function ribbonGeometry(points, colours) {
  const n = points.length / 3;
  const positions = new Float32Array(6 * n);
  const vertexColours = new Float32Array(6 * n);
  for (let k = 0; k < n; k++) {
    const a = Math.max(k - 1, 0);
    const b = Math.min(k + 1, n - 1);
    let dx = points[3 * b] - points[3 * a];
    let dy = points[3 * b + 1] - points[3 * a + 1];
    const length = Math.hypot(dx, dy) || 1;
    dx /= length;
    dy /= length;
    const half = TRACK_WIDTH / 2;
    positions.set([points[3 * k] - dy * half, points[3 * k + 1] + dx * half, points[3 * k + 2]], 6 * k);
    positions.set([points[3 * k] + dy * half, points[3 * k + 1] - dx * half, points[3 * k + 2]], 6 * k + 3);
    vertexColours.set(colours.subarray(3 * k, 3 * k + 3), 6 * k);
    vertexColours.set(colours.subarray(3 * k, 3 * k + 3), 6 * k + 3);
  }
  const index = [];
  for (let k = 0; k + 1 < n; k++) index.push(2 * k, 2 * k + 1, 2 * k + 2, 2 * k + 1, 2 * k + 3, 2 * k + 2);
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.Float32BufferAttribute(positions, 3));
  geometry.setAttribute('color', new THREE.Float32BufferAttribute(vertexColours, 3));
  geometry.setIndex(index);
  return geometry;
}

// The track's group and setFrame(index), which shows the ribbon up to that frame.
export function buildTrack(data, centres) {
  const frames = trackFrames(centres, data.times.length);
  const { points, modes } = trackPoints(data, centres, frames);
  const colours = new Float32Array(points.length);
  const c = new THREE.Color();
  modes.forEach((m, k) => {
    c.setHex(m >= 0 ? PALETTE[m % PALETTE.length] : 0x333333);
    colours.set([c.r, c.g, c.b], 3 * k);
  });
  const group = new THREE.Group();
  group.name = 'track';
  const lineGeometry = new THREE.BufferGeometry();
  lineGeometry.setAttribute('position', new THREE.Float32BufferAttribute(points, 3));
  lineGeometry.setAttribute('color', new THREE.Float32BufferAttribute(colours, 3));
  group.add(new THREE.Line(lineGeometry, new THREE.LineBasicMaterial({ vertexColors: true, transparent: true, opacity: 0.5 })));
  const ribbon = new THREE.Mesh(
    ribbonGeometry(points, colours),
    new THREE.MeshBasicMaterial({
      vertexColors: true,
      side: THREE.DoubleSide,
      polygonOffset: true,
      polygonOffsetFactor: -2,
      polygonOffsetUnits: -2,
    }),
  );
  group.add(ribbon);
  let drawn = 0;
  function setFrame(frame) {
    // Points whose frame is at most `frame`.
    let lo = 0;
    let hi = frames.length;
    while (lo < hi) {
      const mid = (lo + hi) >> 1;
      if (frames[mid] <= frame) lo = mid + 1;
      else hi = mid;
    }
    drawn = lo;
    ribbon.geometry.setDrawRange(0, 6 * Math.max(drawn - 1, 0));
  }
  setFrame(0);
  return { group, points, modes, setFrame, drawn: () => drawn };
}
