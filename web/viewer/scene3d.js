// The 3D view (three.js r111, global THREE): renderer, camera and orbit controls around the relief mesh and the finger.
// Frame of the scene = the relief frame of docs/relief.md: x right, y up, z toward the user, mm.
import { createFingerModel } from './finger3d.js';
import { createReliefMesh } from './relief_mesh.js';

// Software WebGL (SwiftShader, llvmpipe: a machine without a GPU) draws a multisampled picture
// at a fraction of the speed: there the view is drawn without antialiasing, less often.
export function isSoftwareRenderer() {
  const gl = document.createElement('canvas').getContext('webgl');
  const info = gl && gl.getExtension('WEBGL_debug_renderer_info');
  const name = info ? String(gl.getParameter(info.UNMASKED_RENDERER_WEBGL)) : '';
  return /swiftshader|llvmpipe|softpipe|software/i.test(name);
}

// The view, drawn into a canvas filling container (it follows the container's size).
export function createScene3d(container, softwareRenderer) {
  const renderer = new THREE.WebGLRenderer({ antialias: !softwareRenderer });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  container.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0x0d0f13);
  const camera = new THREE.PerspectiveCamera(40, 1, 1, 10000);
  camera.up.set(0, 1, 0);
  camera.position.set(80, -60, 420);
  const controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.screenSpacePanning = true;
  controls.target.set(80, 60, 0);
  controls.update();
  let viewDirty = true;
  controls.addEventListener('change', () => { viewDirty = true; });

  scene.add(new THREE.AmbientLight(0xffffff, 0.45));
  const sun = new THREE.DirectionalLight(0xffffff, 0.75);
  sun.position.set(0.4, 0.8, 1.0);
  scene.add(sun);

  const relief = createReliefMesh();
  scene.add(relief.mesh);
  const finger = createFingerModel(scene);

  const raycaster = new THREE.Raycaster();
  const pointer = new THREE.Vector2();
  const hits = [];
  let drewFrame = false;  // a frame has been put on the mesh since the last render

  // Each change below is drawn by the next render().
  const redrawing = (change) => (...args) => { change(...args); viewDirty = true; };

  function showFrame(frame, reliefHeight_mm, textured) {
    relief.showFrame(frame, reliefHeight_mm, textured);
    drewFrame = true;
  }

  // The camera looks at the relief from the user's side (+z), a little from below and right,
  // far enough for the whole relief to fill the view.
  function placeCamera(frame, reliefHeight_mm) {
    const width_mm = (frame.columns - 1) * frame.spacing_mm, height_mm = (frame.rows - 1) * frame.spacing_mm;
    const halfTan = Math.tan(camera.fov * Math.PI / 360);
    const distance_mm = 1.2 * Math.max(height_mm / 2 / halfTan, width_mm / 2 / (halfTan * camera.aspect));
    const centre = new THREE.Vector3(width_mm / 2, height_mm / 2, reliefHeight_mm / 2);
    const direction = new THREE.Vector3(0.3, -0.45, 1).normalize();
    controls.target.copy(centre);
    camera.position.copy(centre).addScaledVector(direction, distance_mm + reliefHeight_mm);
    controls.update();
  }

  // The relief point under the pointer (client coordinates), or null.
  function pick(clientX, clientY) {
    if (!relief.mesh.visible) return null;
    const rect = renderer.domElement.getBoundingClientRect();
    pointer.set(((clientX - rect.left) / rect.width) * 2 - 1, -((clientY - rect.top) / rect.height) * 2 + 1);
    raycaster.setFromCamera(pointer, camera);
    hits.length = 0;
    raycaster.intersectObject(relief.mesh, false, hits);
    return hits.length > 0 ? hits[0].point : null;
  }

  function resize() {
    const w = container.clientWidth, h = container.clientHeight;
    if (w === 0 || h === 0) return;
    renderer.setSize(w, h, false);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    viewDirty = true;
  }
  new ResizeObserver(resize).observe(container);
  resize();

  // Draws when something changed; true when a frame was drawn for the first time since shown.
  function render() {
    if (!viewDirty) return false;
    renderer.render(scene, camera);
    viewDirty = false;
    const shown = drewFrame;
    drewFrame = false;
    return shown;
  }

  // While a page steers, dragging does not orbit; the target ring goes when it stops.
  function setSteeringControls(on) {
    controls.enableRotate = !on;
    if (!on) finger.showSteerTarget(null);
  }

  return {
    setDevice: redrawing(finger.setDevice), showFrame: redrawing(showFrame), setTextured: redrawing(relief.setTextured),
    placeCamera: redrawing(placeCamera), showSample: redrawing(finger.showSample),
    showSteerTarget: redrawing(finger.showSteerTarget), pick, render,
    setSteeringControls: redrawing(setSteeringControls), canvas: renderer.domElement,
  };
}
