// The mloco browser replay: plays an embedded recording in 3D with play/pause, a time slider, speed
// control, the event list and the locomotion-mode timeline, the executed route drawn on the ground,
// and a follow camera for runs longer than the view. Exposes window.mlocoReplay for tests.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { readReplayData, frameBefore, modeAt, robotCentres } from './data.js';
import { FollowCamera, FOLLOW_WINDOW, fadeOccluders, leavesView, pathAt, smoothedPath } from './follow.js';
import { buildWorld, buildRobot, buildMarkers, motionBounds, PALETTE } from './scene.js';
import { STYLE } from './style.js';
import { buildTrack } from './track.js';

// A run whose motion (every body origin over the episode) spans more than this [m] is shown around
// the robot instead of whole, and followed if its path leaves that first view.
const WHOLE_VIEW_SPAN = 4.0;
// Around the robot, the view frames this much more than the robot's own size [m].
const LOCAL_VIEW_MARGIN = 2.0;
// On a long run the marker paths show only the last MARKER_TRAIL seconds [s], so that minutes of
// paths do not cover the ground track.
const MARKER_TRAIL = 4.0;

function element(tag, attributes = {}, parent = null) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attributes)) {
    if (k === 'text') e.textContent = v;
    else e.setAttribute(k, v);
  }
  if (parent) parent.appendChild(e);
  return e;
}

const hex = (n) => '#' + n.toString(16).padStart(6, '0');
const formatTime = (t) => t.toFixed(2) + ' s';

// Diagonal of the box around the body origins in frame f plus the shapes' reach [m].
function robotSize(data, f) {
  const box = new THREE.Box3();
  const v = new THREE.Vector3();
  for (let b = 0; b < data.bodies.length; b++) {
    const o = f * data.perFrame + 7 * b;
    box.expandByPoint(v.set(data.frameValues[o], data.frameValues[o + 1], data.frameValues[o + 2]));
  }
  return box.isEmpty() ? 1 : box.getSize(v).length() + 0.2;
}

// The chase view's direction: behind the run's overall heading (from its first to its last centre;
// +x when it goes nowhere), a little to its right, and above.
function chaseDirection(centres) {
  const n = centres.length / 3;
  let hx = centres[3 * (n - 1)] - centres[0];
  let hy = centres[3 * (n - 1) + 1] - centres[1];
  const length = Math.hypot(hx, hy);
  if (length < 0.5) [hx, hy] = [1, 0];
  else [hx, hy] = [hx / length, hy / length];
  return new THREE.Vector3(-hx + 0.4 * hy, -hy - 0.4 * hx, 0.75);
}

function start() {
  const data = readReplayData(document);
  const style = element('style', { text: STYLE });
  document.head.appendChild(style);
  document.title = `mloco replay: ${data.robot} in ${data.world}`;

  const app = element('div', { id: 'app' }, document.body);
  const view = element('div', { id: 'view' }, app);
  const side = element('div', { id: 'side' }, app);
  const bar = element('div', { id: 'bar' }, app);

  // --- 3D view -----------------------------------------------------------------------------------
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setClearColor(0xeef3f8);
  view.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.add(new THREE.HemisphereLight(0xffffff, 0x8a7a60, 1.6));
  const sun = new THREE.DirectionalLight(0xffffff, 1.8);
  sun.position.set(3, -4, 8);
  scene.add(sun);
  const bounds = motionBounds(data);
  const world = buildWorld(data, bounds);
  scene.add(world);
  const walls = world.children.filter((o) => o.userData.kind === 'wall');
  world.updateMatrixWorld(true);
  const centres = robotCentres(data);
  const track = buildTrack(data, centres);
  scene.add(track.group);
  const { robot, bodies } = buildRobot(data);
  scene.add(robot);
  const markers = buildMarkers(data);
  scene.add(markers.group);

  const camera = new THREE.PerspectiveCamera(40, 1, 0.02, 500);
  camera.up.set(0, 0, 1);
  const controls = new OrbitControls(camera, renderer.domElement);
  const wholeCentre = bounds.getCenter(new THREE.Vector3());
  const wholeExtent = Math.max(bounds.getSize(new THREE.Vector3()).length(), 1.4) + 0.8;
  // A long run is framed around the robot: its size in the first frame plus a margin.
  const longRun = bounds.getSize(new THREE.Vector3()).length() > WHOLE_VIEW_SPAN;
  const localExtent = Math.max(robotSize(data, 0), 1.4) + LOCAL_VIEW_MARGIN;
  const followPath = smoothedPath(data.times, centres, FOLLOW_WINDOW);
  const followPoint = (t, out) => pathAt(data.times, followPath, t, out);
  const follow = new FollowCamera(camera, controls, followPoint);
  const viewpoints = {
    side: new THREE.Vector3(0.15, -1, 0.12),
    front: new THREE.Vector3(1, 0.1, 0.12),
    '3d': new THREE.Vector3(0.8, -1, 0.55),
    // From behind and above, looking along the way: into a passage, over the ground track.
    chase: chaseDirection(centres),
  };
  // Short runs are seen whole; long ones around where the robot is now.
  function lookFrom(name) {
    const centre = longRun ? followPoint(time, new THREE.Vector3()) : wholeCentre;
    const d = viewpoints[name].clone().normalize().multiplyScalar((longRun ? localExtent : wholeExtent) * 1.25);
    camera.position.copy(centre).add(d);
    controls.target.copy(centre);
    follow.recentre();
    controls.update();
    requestRender();
  }

  // --- header, controls, timeline -----------------------------------------------------------------
  const header = element('div', { id: 'header' }, view);
  element('div', { class: 'title', text: `${data.robot} in ${data.world}` }, header);
  const modeLabel = element('div', { id: 'mode', class: 'mode' }, header);
  const views = element('div', { id: 'views' }, view);
  for (const name of Object.keys(viewpoints)) {
    const b = element('button', { text: name, 'data-view': name }, views);
    b.addEventListener('click', () => lookFrom(name));
  }
  const followButton = element('button', { id: 'follow', text: 'follow', title: 'keep the robot in view (key F)' }, views);
  followButton.addEventListener('click', () => setFollow(!follow.enabled));

  const play = element('button', { id: 'play', text: '\u25b6 play' }, bar);
  const slider = element('input', { id: 'slider', type: 'range', min: 0, max: data.times.length - 1, step: 1, value: 0 }, bar);
  const clock = element('span', { id: 'clock' }, bar);
  const speedLabel = element('label', { text: 'speed ' }, bar);
  const speed = element('select', { id: 'speed' }, speedLabel);
  for (const s of [0.1, 0.25, 0.5, 1, 2, 4]) {
    const o = element('option', { value: s, text: s + '\u00d7' }, speed);
    if (s === 1) o.selected = true;
  }
  const timeline = element('div', { id: 'timeline' }, bar);
  const t0 = data.times[0];
  const t1 = data.times[data.times.length - 1];
  const span = Math.max(t1 - t0, 1e-6);
  const pct = (t) => (100 * (Math.min(Math.max(t, t0), t1) - t0)) / span + '%';
  data.modes.forEach((m, i) => {
    const end = i + 1 < data.modes.length ? data.modes[i + 1].time : t1;
    const seg = element('div', { class: 'segment', title: `${m.mode} from ${formatTime(m.time)}` }, timeline);
    seg.style.left = pct(m.time);
    seg.style.width = `calc(${pct(end)} - ${pct(m.time)})`;
    seg.style.background = hex(PALETTE[i % PALETTE.length]);
    element('span', { text: m.mode }, seg);
  });
  for (const e of data.events) {
    const tick = element('div', { class: 'tick ' + e.kind, title: `${e.kind}: ${e.text}` }, timeline);
    tick.style.left = pct(e.time);
  }
  const cursor = element('div', { id: 'cursor' }, timeline);
  timeline.addEventListener('click', (ev) => {
    const r = timeline.getBoundingClientRect();
    setTime(t0 + ((ev.clientX - r.left) / r.width) * span);
  });

  element('h2', { text: 'events' }, side);
  const list = element('ol', { id: 'events' }, side);
  const items = data.events.map((e) => {
    const li = element('li', { class: e.kind }, list);
    element('span', { class: 'time', text: formatTime(e.time) }, li);
    element('span', { class: 'kind', text: e.kind }, li);
    element('span', { class: 'text', text: e.text }, li);
    li.addEventListener('click', () => setTime(e.time));
    return li;
  });
  if (data.events.length === 0) element('li', { class: 'none', text: 'no events' }, list);
  element('h2', { text: 'markers' }, side);
  const legend = element('ul', { id: 'legend' }, side);
  data.markers.forEach((name, m) => {
    const li = element('li', {}, legend);
    element('span', { class: 'swatch' }, li).style.background = hex(PALETTE[m % PALETTE.length]);
    element('span', { text: name }, li);
  });

  // --- state --------------------------------------------------------------------------------------
  let time = t0;
  let frame = 0;
  let playing = false;
  let needsRender = true;
  const qa = new THREE.Quaternion();
  const qb = new THREE.Quaternion();
  function requestRender() {
    needsRender = true;
  }

  function applyPose(t) {
    const i = frameBefore(data.times, t);
    const j = Math.min(i + 1, data.times.length - 1);
    const dt = data.times[j] - data.times[i];
    const s = dt > 0 ? Math.min(Math.max((t - data.times[i]) / dt, 0), 1) : 0;
    const v = data.frameValues;
    const a = i * data.perFrame;
    const b = j * data.perFrame;
    bodies.forEach((g, k) => {
      const oa = a + 7 * k;
      const ob = b + 7 * k;
      g.position.set(v[oa] + (v[ob] - v[oa]) * s, v[oa + 1] + (v[ob + 1] - v[oa + 1]) * s, v[oa + 2] + (v[ob + 2] - v[oa + 2]) * s);
      qa.set(v[oa + 3], v[oa + 4], v[oa + 5], v[oa + 6]);
      qb.set(v[ob + 3], v[ob + 4], v[ob + 5], v[ob + 6]);
      g.quaternion.slerpQuaternions(qa, qb, s);
    });
    const m0 = bodies.length * 7;
    markers.points.forEach((p, m) => {
      const oa = a + m0 + 3 * m;
      const ob = b + m0 + 3 * m;
      p.position.set(v[oa] + (v[ob] - v[oa]) * s, v[oa + 1] + (v[ob + 1] - v[oa + 1]) * s, v[oa + 2] + (v[ob + 2] - v[oa + 2]) * s);
    });
    return s < 0.5 ? i : j;
  }

  function setTime(t) {
    time = Math.min(Math.max(Number(t), t0), t1);
    const index = applyPose(time);
    frame = index;
    slider.value = index;
    track.setFrame(index);
    if (longRun) {
      const from = frameBefore(data.times, time - MARKER_TRAIL);
      for (const line of markers.paths) line.geometry.setDrawRange(from, index - from + 1);
    }
    follow.update(time);
    clock.textContent = `${formatTime(time)} / ${formatTime(t1)}`;
    cursor.style.left = pct(time);
    const mode = modeAt(data.modes, time);
    modeLabel.textContent = mode ? 'mode: ' + mode : '';
    data.events.forEach((e, k) => items[k].classList.toggle('past', e.time <= time + 1e-9));
    requestRender();
    return time;
  }

  function setPlaying(on) {
    playing = on;
    if (playing && time >= t1) setTime(t0);
    play.textContent = playing ? '\u275a\u275a pause' : '\u25b6 play';
  }
  play.addEventListener('click', () => setPlaying(!playing));
  slider.addEventListener('input', () => setTime(data.times[Number(slider.value)]));
  controls.addEventListener('change', () => {
    follow.userChanged(time);
    requestRender();
  });

  function setFollow(on) {
    follow.setEnabled(on, time);
    followButton.classList.toggle('on', on);
    followButton.setAttribute('aria-pressed', String(on));
    requestRender();
  }
  document.addEventListener('keydown', (ev) => {
    if (ev.ctrlKey || ev.metaKey || ev.altKey || ev.repeat) return;
    if (ev.key === 'f' || ev.key === 'F') setFollow(!follow.enabled);
  });

  function resize() {
    const w = view.clientWidth;
    const h = view.clientHeight;
    renderer.setSize(w, h);
    camera.aspect = w / Math.max(h, 1);
    camera.updateProjectionMatrix();
    requestRender();
  }
  window.addEventListener('resize', resize);

  let last = performance.now();
  function loop(now) {
    const dt = Math.min((now - last) / 1000, 0.1);
    last = now;
    if (playing) {
      setTime(time + dt * Number(speed.value));
      if (time >= t1) setPlaying(false);
    }
    if (follow.glide(dt, time)) requestRender();
    if (needsRender) {
      render();
      needsRender = false;
    }
    requestAnimationFrame(loop);
  }

  let faded = 0;
  const bodyPoints = bodies.map(() => new THREE.Vector3());
  function render() {
    if (walls.length) {
      bodies.forEach((g, k) => bodyPoints[k].copy(g.position));
      faded = fadeOccluders(camera, walls, bodyPoints);
    }
    renderer.render(scene, camera);
  }

  function toPage(p) {
    const q = p.clone().project(camera);
    const r = renderer.domElement.getBoundingClientRect();
    return {
      x: r.left + ((q.x + 1) / 2) * r.width,
      y: r.top + ((1 - q.y) / 2) * r.height,
      visible: Math.abs(q.x) <= 1 && Math.abs(q.y) <= 1 && q.z < 1,
    };
  }

  resize();
  lookFrom(longRun ? 'chase' : 'side');
  // Followed by default when the robot's path leaves this first view (or walks off into its depth).
  setFollow(leavesView(camera, centres, 2 * camera.position.distanceTo(controls.target)));
  setTime(t0);
  render();
  requestAnimationFrame(loop);

  window.mlocoReplay = {
    ready: true,
    frameCount: data.times.length,
    startTime: t0,
    endTime: t1,
    events: data.events.map((e) => ({ ...e })),
    modes: data.modes.map((m) => ({ ...m })),
    // Moves to time t and draws (unless draw is false).
    setTime: (t, draw = true) => {
      const r = setTime(t);
      if (draw) render();
      return r;
    },
    // The robot's centre as drawn now (the mean of its body origins).
    centre: () => bodies.reduce((c, g) => c.add(g.position), new THREE.Vector3()).divideScalar(bodies.length).toArray(),
    currentTime: () => time,
    frameIndex: () => Number(slider.value),
    play: () => setPlaying(true),
    pause: () => setPlaying(false),
    lookFrom,
    longRun,
    follow: {
      enabled: () => follow.enabled,
      set: (on) => {
        setFollow(Boolean(on));
        render();
      },
      target: () => controls.target.toArray(),
      camera: () => camera.position.toArray(),
      point: (t) => followPoint(t, new THREE.Vector3()).toArray(),
    },
    fadedWalls: () => faded,
    // The ground track: its point count, how many are drawn now, point k (x y z) and its mode index.
    track: () => ({
      points: track.points.length / 3,
      drawn: track.drawn(),
      frame,
      at: (k) => Array.from(track.points.subarray(3 * k, 3 * k + 3)),
      mode: (k) => track.modes[k],
    }),
    // Where a point of W appears now, in CSS pixels of the page.
    projectPoint: (p) => toPage(new THREE.Vector3(p[0], p[1], p[2])),
    // Where body `name`'s origin appears now, in CSS pixels of the page (for the browser test).
    project: (name) => {
      const g = bodies.find((b) => b.name === name);
      if (!g) return null;
      return toPage(g.getWorldPosition(new THREE.Vector3()));
    },
  };
}

try {
  start();
} catch (error) {
  const box = document.createElement('pre');
  box.id = 'error';
  box.textContent = 'mloco replay failed: ' + (error && error.message ? error.message : error);
  document.body.appendChild(box);
  window.mlocoReplay = { ready: false, error: String(error && error.message ? error.message : error) };
  throw error;
}
