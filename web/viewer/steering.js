// Steering (--allow-control): Take the finger / Hand back, and move messages to the relief point under the pointer.
import { send } from './connection.js';
import { ui } from './dom.js';
import { hook } from './hook.js';
import { reliefHeightAt, shared } from './state.js';

const MOVE_MIN_INTERVAL_MS = 1000 / 60;   // at most ~60 move messages a second

let scene3d = null;
let steering = false;                     // this page has taken the finger
let steerTarget = null, lastMoveSent_ms = -Infinity, moveTimer = null;

// Whether this page has the finger; it never has it once the run has ended.
export function setSteering(on) {
  steering = on && !shared.runEnded;
  ui.take.disabled = steering || shared.runEnded !== null;
  ui.release.disabled = !steering;
  ui.steerHint.hidden = !steering;
  ui.scene.classList.toggle('steering-on', steering);
  scene3d.setSteeringControls(steering);
  steerTarget = null;
  if (moveTimer !== null) { clearTimeout(moveTimer); moveTimer = null; }
}

// Sends the newest steering target now or, within MOVE_MIN_INTERVAL_MS of the last, then.
function sendMove() {
  moveTimer = null;
  if (!steering || !steerTarget) return;
  if (send({ type: 'move', x_mm: steerTarget[0], y_mm: steerTarget[1] })) hook.steerTarget = steerTarget;
  lastMoveSent_ms = performance.now();
  steerTarget = null;
}

// The buttons and the pointer over the 3D view (view: the scene3d whose relief is steered over).
export function initSteering(view) {
  scene3d = view;
  ui.take.addEventListener('click', () => { if (send({ type: 'take' })) setSteering(true); });
  ui.release.addEventListener('click', () => { send({ type: 'release' }); setSteering(false); });
  scene3d.canvas.addEventListener('pointermove', (event) => {
    if (!steering || event.shiftKey) return;
    const point = scene3d.pick(event.clientX, event.clientY);
    if (!point) return;
    const device = (shared.hello && shared.hello.device) || {};
    const lo = device.workspace_min_mm || [-Infinity, -Infinity], hi = device.workspace_max_mm || [Infinity, Infinity];
    const round = (value) => Math.round(value * 100) / 100;
    const x_mm = round(Math.min(hi[0], Math.max(lo[0], point.x))), y_mm = round(Math.min(hi[1], Math.max(lo[1], point.y)));
    steerTarget = [x_mm, y_mm];
    const surface = reliefHeightAt(x_mm, y_mm);
    scene3d.showSteerTarget(x_mm, y_mm, surface && surface.height_mm !== null ? surface.height_mm : 0);
    const wait_ms = lastMoveSent_ms + MOVE_MIN_INTERVAL_MS - performance.now();
    if (wait_ms <= 0) sendMove();
    else if (moveTimer === null) moveTimer = setTimeout(sendMove, wait_ms);
  });
}
