// The follow camera: keeps the robot in view on runs longer than the view. It aims at a smoothed path
// of the robot's centre (a triangular moving average over FOLLOW_WINDOW seconds either side), so the
// gait's sway and bounce do not shake the picture, and it moves the camera and the orbit target by the
// same amount: the user's orbit angle, zoom and pan offset are kept.
import * as THREE from 'three';
import { frameBefore } from './data.js';

export const FOLLOW_WINDOW = 1.0; // [s] half-width of the smoothing window
const GLIDE_TIME = 0.25; // [s] wall-clock time constant of the glide when the follow is switched on

// Triangular-weighted average of `centres` (x y z per frame) over |t' - t| < halfWindow. The window is
// cut at the ends of the recording; the result depends only on the recording, not on how it is played.
export function smoothedPath(times, centres, halfWindow) {
  const n = times.length;
  const path = new Float64Array(3 * n);
  let lo = 0;
  let hi = 0;
  for (let f = 0; f < n; f++) {
    const t = times[f];
    while (times[lo] < t - halfWindow) lo++;
    while (hi + 1 < n && times[hi + 1] < t + halfWindow) hi++;
    let w = 0;
    let x = 0;
    let y = 0;
    let z = 0;
    for (let g = lo; g <= hi; g++) {
      const wg = Math.max(1 - Math.abs(times[g] - t) / halfWindow, 0);
      w += wg;
      x += wg * centres[3 * g];
      y += wg * centres[3 * g + 1];
      z += wg * centres[3 * g + 2];
    }
    if (w <= 0) {
      w = 1;
      x = centres[3 * f];
      y = centres[3 * f + 1];
      z = centres[3 * f + 2];
    }
    path[3 * f] = x / w;
    path[3 * f + 1] = y / w;
    path[3 * f + 2] = z / w;
  }
  return path;
}

// The path at time t, linearly interpolated between frames.
export function pathAt(times, path, t, out = new THREE.Vector3()) {
  const i = frameBefore(times, t);
  const j = Math.min(i + 1, times.length - 1);
  const dt = times[j] - times[i];
  const s = dt > 0 ? Math.min(Math.max((t - times[i]) / dt, 0), 1) : 0;
  return out.set(
    path[3 * i] + (path[3 * j] - path[3 * i]) * s,
    path[3 * i + 1] + (path[3 * j + 1] - path[3 * i + 1]) * s,
    path[3 * i + 2] + (path[3 * j + 2] - path[3 * i + 2]) * s,
  );
}

// Whether the path (x y z triples) leaves the camera's view: a point projects outside it, or lies
// more than `farthest` from the camera (drawn at less than half the size it has at the target when
// `farthest` is twice the camera's distance to its target).
export function leavesView(camera, points, farthest) {
  const p = new THREE.Vector3();
  camera.updateMatrixWorld();
  for (let k = 0; k < points.length; k += 3) {
    p.set(points[k], points[k + 1], points[k + 2]);
    if (p.distanceTo(camera.position) > farthest) return true;
    p.project(camera);
    if (!(Math.abs(p.x) <= 1 && Math.abs(p.y) <= 1 && p.z < 1)) return true;
  }
  return false;
}

// Moves a camera and its OrbitControls along with a point. `offset` is where the orbit target sits
// relative to the followed point: zero unless the user panned while following, and it glides back
// to zero when the follow is switched on.
export class FollowCamera {
  constructor(camera, controls, pointAt) {
    this.camera = camera;
    this.controls = controls;
    this.pointAt = pointAt;
    this.enabled = false;
    this.offset = new THREE.Vector3();
    this.gliding = false;
    this.interacting = false;
    this.moving = false;
    this.scratch = new THREE.Vector3();
    controls.addEventListener('start', () => (this.interacting = true));
    controls.addEventListener('end', () => (this.interacting = false));
  }

  // After the user dragged the view: a pan while following becomes the new offset.
  userChanged(time) {
    if (!this.enabled || this.moving || !this.interacting) return;
    this.offset.copy(this.controls.target).sub(this.pointAt(time, this.scratch));
    this.gliding = false;
  }

  setEnabled(on, time) {
    this.enabled = on;
    if (!on) return;
    this.offset.copy(this.controls.target).sub(this.pointAt(time, this.scratch));
    this.gliding = this.offset.lengthSq() > 1e-8;
  }

  // Aims at the followed point (plus the offset) at `time`.
  update(time) {
    if (!this.enabled) return;
    const goal = this.pointAt(time, this.scratch).add(this.offset);
    const shift = goal.sub(this.controls.target);
    if (shift.lengthSq() === 0) return;
    this.camera.position.add(shift);
    this.controls.target.add(shift);
    this.moving = true;
    this.controls.update();
    this.moving = false;
  }

  // Advances the glide by `dt` seconds of wall-clock time; true while it still moves.
  glide(dt, time) {
    if (!this.enabled || !this.gliding) return false;
    this.offset.multiplyScalar(Math.exp(-dt / GLIDE_TIME));
    if (this.offset.lengthSq() < 1e-6) {
      this.offset.set(0, 0, 0);
      this.gliding = false;
    }
    this.update(time);
    return true;
  }

  // Looks at the followed point again from where the camera is now (the view buttons use this).
  recentre() {
    this.offset.set(0, 0, 0);
    this.gliding = false;
  }
}

// Walls between the camera and the robot are drawn see-through (FADED_OPACITY), so that neither a
// passage's walls nor one passed on the way hide the robot. `targets` are the points that must stay
// visible (the robot's body origins). Returns how many walls are faded.
const FADED_OPACITY = 0.22;
export function fadeOccluders(camera, walls, targets) {
  const ray = new THREE.Raycaster();
  const direction = new THREE.Vector3();
  let faded = 0;
  const hidden = new Set();
  for (const p of targets) {
    direction.copy(p).sub(camera.position);
    const far = direction.length();
    if (far <= 0) continue;
    ray.set(camera.position, direction.divideScalar(far));
    ray.far = far;
    for (const hit of ray.intersectObjects(walls, false)) hidden.add(hit.object);
  }
  for (const wall of walls) {
    const fade = hidden.has(wall);
    if (fade) faded++;
    const m = wall.material;
    if (m.transparent === fade) continue;
    m.transparent = fade;
    m.opacity = fade ? FADED_OPACITY : 1;
    m.depthWrite = !fade;
    m.needsUpdate = true;
  }
  return faded;
}
