// The device and the finger in 3D: anchors, workspace box, wires coloured by tension, thimble, proxy, force arrow, steering target.
import { tensionRgb } from './colours.js';

const FORCE_ARROW_MM_PER_N = 10;
const THIMBLE_RADIUS_MM = 3, PROXY_RADIUS_MM = 1.8;

// Its objects, hidden until there is something to show, are added to scene.
export function createFingerModel(scene) {
  const thimble = new THREE.Mesh(new THREE.SphereBufferGeometry(THIMBLE_RADIUS_MM, 24, 16),
    new THREE.MeshPhongMaterial({ color: 0xf2f2f2, emissive: 0x303030, shininess: 60 }));
  const proxy = new THREE.Mesh(new THREE.SphereBufferGeometry(PROXY_RADIUS_MM, 16, 12),
    new THREE.MeshBasicMaterial({ color: 0xffd23f }));
  const forceArrow = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(), 1, 0x58c47c, 4, 2.5);
  const steerMarker = new THREE.Mesh(new THREE.RingBufferGeometry(2.5, 3.5, 24),
    new THREE.MeshBasicMaterial({ color: 0xe6b450, side: THREE.DoubleSide, depthTest: false, transparent: true, opacity: 0.9 }));
  for (const o of [thimble, proxy, forceArrow, steerMarker]) { o.visible = false; scene.add(o); }

  // The wires (one segment each, anchor -> thimble), the anchors and the workspace box.
  const wireGeometry = new THREE.BufferGeometry();
  const wires = new THREE.LineSegments(wireGeometry, new THREE.LineBasicMaterial({ vertexColors: THREE.VertexColors }));
  wires.visible = false;
  wires.frustumCulled = false;
  scene.add(wires);
  const deviceGroup = new THREE.Group();
  scene.add(deviceGroup);
  let anchors_mm = [], tensionMin_n = 0, tensionMax_n = 1;

  // The device of a hello message: its anchors, workspace and tension limits.
  function setDevice(device) {
    while (deviceGroup.children.length > 0) {
      const child = deviceGroup.children[0];
      deviceGroup.remove(child);
      if (child.geometry) child.geometry.dispose();
      if (child.material) child.material.dispose();
    }
    anchors_mm = Array.isArray(device.anchors_mm) ? device.anchors_mm.filter((a) => Array.isArray(a) && a.length === 3) : [];
    tensionMin_n = Number(device.tension_min_n) || 0;
    tensionMax_n = Number(device.tension_max_n) || 1;
    const positions = new Float32Array(anchors_mm.length * 6), colours = new Float32Array(anchors_mm.length * 6);
    anchors_mm.forEach((a, k) => positions.set(a, k * 6));
    wireGeometry.setAttribute('position', new THREE.BufferAttribute(positions, 3).setUsage(THREE.DynamicDrawUsage));
    wireGeometry.setAttribute('color', new THREE.BufferAttribute(colours, 3).setUsage(THREE.DynamicDrawUsage));
    const anchorGeometry = new THREE.BoxBufferGeometry(6, 6, 6);
    const anchorMaterial = new THREE.MeshLambertMaterial({ color: 0x8a93a3 });
    for (const a of anchors_mm) {
      const box = new THREE.Mesh(anchorGeometry, anchorMaterial);
      box.position.set(a[0], a[1], a[2]);
      deviceGroup.add(box);
    }
    const lo = device.workspace_min_mm, hi = device.workspace_max_mm;
    if (Array.isArray(lo) && Array.isArray(hi) && lo.length === 3 && hi.length === 3) {
      const box = new THREE.Box3(new THREE.Vector3(...lo), new THREE.Vector3(...hi));
      const helper = new THREE.Box3Helper(box, 0x3a4150);
      deviceGroup.add(helper);
    }
    wires.visible = false;
  }

  const dir = new THREE.Vector3();
  // One haptic sample: where the thimble and the proxy are, the force, each wire's tension.
  function showSample(sample) {
    const t = sample.thimble_mm, pr = sample.proxy_mm, f = sample.force_n;
    const finite3 = (a) => Number.isFinite(a[0]) && Number.isFinite(a[1]) && Number.isFinite(a[2]);
    thimble.visible = finite3(t);
    if (thimble.visible) thimble.position.set(t[0], t[1], t[2]);
    proxy.visible = finite3(pr);
    if (proxy.visible) proxy.position.set(pr[0], pr[1], pr[2]);
    const force_n = finite3(f) ? Math.hypot(f[0], f[1], f[2]) : 0;
    forceArrow.visible = thimble.visible && force_n > 0.01;
    if (forceArrow.visible) {
      dir.set(f[0], f[1], f[2]).divideScalar(force_n);
      const length_mm = force_n * FORCE_ARROW_MM_PER_N;
      forceArrow.position.copy(thimble.position);
      forceArrow.setDirection(dir);
      forceArrow.setLength(length_mm, Math.min(5, 0.35 * length_mm), Math.min(3, 0.25 * length_mm));
    }
    const positions = wireGeometry.getAttribute('position'), colours = wireGeometry.getAttribute('color');
    const count = Math.min(anchors_mm.length, sample.tensions_n.length);
    wires.visible = thimble.visible && count > 0;
    if (wires.visible) {
      for (let k = 0; k < count; ++k) {
        positions.array.set(t, k * 6 + 3);
        const c = tensionRgb(sample.tensions_n[k], tensionMin_n, tensionMax_n);
        colours.array.set(c, k * 6);
        colours.array.set(c, k * 6 + 3);
      }
      wireGeometry.setDrawRange(0, 2 * count);
      positions.needsUpdate = true;
      colours.needsUpdate = true;
    }
  }

  // The ring at the steering target, just above the surface there (surface_mm); null x_mm hides it.
  function showSteerTarget(x_mm, y_mm, surface_mm) {
    steerMarker.visible = x_mm !== null;
    if (steerMarker.visible) steerMarker.position.set(x_mm, y_mm, surface_mm + 0.5);
  }

  return { setDevice, showSample, showSteerTarget };
}
