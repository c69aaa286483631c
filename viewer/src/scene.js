// Builds the three.js scene of a replay: static world geometry, the robot's bodies (one group per
// body holding its shapes) and the marker points with their faint paths. W is z-up (REP-103).
import * as THREE from 'three';

export const PALETTE = [0x0072b2, 0xd55e00, 0x009e73, 0xcc79a7, 0x56b4e9, 0xe69f00, 0x595959, 0x991a1a];

const vec3 = (a) => new THREE.Vector3(a[0], a[1], a[2]);

// The ground plane and its 0.5 m grid, centred on the motion and reaching at least 10 m past it on
// every side (so a long run stays on the grid).
function buildGround(ground, bounds) {
  const group = new THREE.Group();
  const centre = bounds.getCenter(new THREE.Vector3());
  const size = bounds.getSize(new THREE.Vector3());
  const gridSize = 2 * Math.ceil(Math.max(size.x, size.y) / 2 + 10);
  const cx = Math.round(centre.x);
  const cy = Math.round(centre.y);
  const plane = new THREE.Mesh(
    new THREE.PlaneGeometry(Math.max(200, 4 * gridSize), Math.max(200, 4 * gridSize)),
    new THREE.MeshStandardMaterial({ color: 0xd9ccb0, roughness: 1 }),
  );
  plane.position.set(cx, cy, ground.height);
  group.add(plane);
  const grid = new THREE.GridHelper(gridSize, 2 * gridSize, 0x9a8c70, 0xb8aa8c);
  grid.rotation.x = Math.PI / 2;
  grid.position.set(cx, cy, ground.height + 0.001);
  group.add(grid);
  return group;
}

export function buildWorld(data, bounds) {
  const group = new THREE.Group();
  group.name = 'world';
  const scene = data.scene;
  if (scene.ground.enabled) group.add(buildGround(scene.ground, bounds));
  for (const w of scene.water) {
    const sx = w.max[0] - w.min[0];
    const sy = w.max[1] - w.min[1];
    const isWater = w.kind === 'water';
    const mesh = new THREE.Mesh(
      new THREE.BoxGeometry(sx, sy, 0.01),
      new THREE.MeshStandardMaterial({ color: isWater ? 0x4a90d9 : 0x222222, transparent: true, opacity: 0.85 }),
    );
    mesh.position.set(w.min[0] + sx / 2, w.min[1] + sy / 2, scene.ground.height + 0.004);
    mesh.name = w.name;
    group.add(mesh);
  }
  const boxColours = { wall: 0x9e9ea8, ramp: 0xb39e75 };
  for (const b of scene.boxes) {
    const colour = boxColours[b.kind] ?? 0xc7b899;
    const mesh = new THREE.Mesh(new THREE.BoxGeometry(...b.size), new THREE.MeshStandardMaterial({ color: colour }));
    mesh.position.copy(vec3(b.center));
    // Rz(yaw) * Ry(pitch): a ramp's slab is tilted about its own y axis after the yaw.
    mesh.rotation.set(0, b.pitch ?? 0, b.yaw, 'ZYX');
    mesh.name = b.name;
    mesh.userData.kind = b.kind;
    group.add(mesh);
  }
  for (const h of scene.heightfields) group.add(heightfieldMesh(h));
  for (const b of scene.branches) {
    const mesh = new THREE.Mesh(
      new THREE.CylinderGeometry(b.radius, b.radius, b.length, 20),
      new THREE.MeshStandardMaterial({ color: 0x7a4f26, roughness: 0.9 }),
    );
    mesh.position.copy(vec3(b.center));
    mesh.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), vec3(b.direction).normalize());
    mesh.name = b.name;
    group.add(mesh);
  }
  return group;
}

function heightfieldMesh(h) {
  const positions = [];
  for (let iy = 0; iy < h.ny; iy++) {
    for (let ix = 0; ix < h.nx; ix++) {
      positions.push(h.origin[0] + ix * h.cell, h.origin[1] + iy * h.cell, h.heights[iy * h.nx + ix]);
    }
  }
  const index = [];
  for (let iy = 0; iy + 1 < h.ny; iy++) {
    for (let ix = 0; ix + 1 < h.nx; ix++) {
      const a = iy * h.nx + ix;
      index.push(a, a + 1, a + h.nx, a + 1, a + h.nx + 1, a + h.nx);
    }
  }
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.Float32BufferAttribute(positions, 3));
  geometry.setIndex(index);
  geometry.computeVertexNormals();
  const mesh = new THREE.Mesh(geometry, new THREE.MeshStandardMaterial({ color: 0xb5a27e, flatShading: true, side: THREE.DoubleSide }));
  mesh.name = h.name;
  return mesh;
}

export function buildRobot(data) {
  const robot = new THREE.Group();
  robot.name = 'robot';
  const bodies = data.bodies.map((body) => {
    const g = new THREE.Group();
    g.name = body.name;
    for (const s of body.shapes) {
      let geometry;
      if (s.kind === 'box') geometry = new THREE.BoxGeometry(s.size[0], s.size[1], s.size[2]);
      else if (s.kind === 'cylinder') {
        // three.js cylinders run along y; recorded ones along the shape's z.
        geometry = new THREE.CylinderGeometry(s.size[0], s.size[0], s.size[1], 18);
        geometry.rotateX(Math.PI / 2);
      } else geometry = new THREE.SphereGeometry(s.size[0], 20, 14);
      const colour = new THREE.Color(s.colour[0], s.colour[1], s.colour[2]);
      const mesh = new THREE.Mesh(geometry, new THREE.MeshStandardMaterial({ color: colour, roughness: 0.7 }));
      mesh.position.copy(vec3(s.position));
      mesh.quaternion.set(s.quaternion[0], s.quaternion[1], s.quaternion[2], s.quaternion[3]);
      g.add(mesh);
    }
    robot.add(g);
    return g;
  });
  return { robot, bodies };
}

export function buildMarkers(data) {
  const group = new THREE.Group();
  group.name = 'markers';
  const paths = [];
  const points = data.markers.map((name, m) => {
    const mesh = new THREE.Mesh(
      new THREE.SphereGeometry(0.025, 12, 8),
      new THREE.MeshBasicMaterial({ color: PALETTE[m % PALETTE.length] }),
    );
    mesh.name = name;
    group.add(mesh);
    // The marker's path over the whole episode.
    const path = [];
    const base = data.bodies.length * 7 + 3 * m;
    for (let f = 0; f < data.times.length; f++) {
      const o = f * data.perFrame + base;
      path.push(data.frameValues[o], data.frameValues[o + 1], data.frameValues[o + 2]);
    }
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.Float32BufferAttribute(path, 3));
    const line = new THREE.Line(
      geometry,
      new THREE.LineBasicMaterial({ color: PALETTE[m % PALETTE.length], transparent: true, opacity: 0.45 }),
    );
    group.add(line);
    paths.push(line);
    return mesh;
  });
  return { group, points, paths };
}

// Bounding box of every body origin over the episode.
export function motionBounds(data) {
  const box = new THREE.Box3();
  const v = new THREE.Vector3();
  for (let f = 0; f < data.times.length; f++) {
    for (let b = 0; b < data.bodies.length; b++) {
      const o = f * data.perFrame + 7 * b;
      box.expandByPoint(v.set(data.frameValues[o], data.frameValues[o + 1], data.frameValues[o + 2]));
    }
  }
  if (box.isEmpty()) box.set(new THREE.Vector3(-1, -1, 0), new THREE.Vector3(1, 1, 1));
  return box;
}
