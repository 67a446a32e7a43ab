// The replay bar (videt view): Play / Pause, the timeline to seek along, the time shown; the player's status messages.
import { send } from './connection.js';
import { ui } from './dom.js';
import { hook } from './hook.js';

const SEEK_MIN_INTERVAL_MS = 100;         // timeline drag: at most 10 seeks a second

let seekTimer = null, lastSeekSent_ms = -Infinity, timelineDragging = false;
let replayPlaying = false;
let onEnded = null;

function updateReplayTime(t_s, duration_s) {
  const fmt = (x) => (Number.isFinite(x) ? x : 0).toFixed(2);
  ui.replayTime.textContent = `${fmt(t_s)} / ${fmt(duration_s)} s`;
}

// The bar for a hello message: shown in replay, with the recording's duration.
export function showReplayBar(hello) {
  const replay = hello.mode === 'replay';
  ui.replay.hidden = !replay;
  if (replay) {
    ui.timeline.max = String(Math.max(0, Number(hello.duration_s) || 0));
    updateReplayTime(Number(ui.timeline.value) || 0, Number(hello.duration_s) || 0);
  }
}

// A replay status message: where the player is, whether it plays, whether it has stopped.
export function onReplay(message) {
  const t_s = Number(message.t_s), duration_s = Number(message.duration_s);
  hook.replay = { t_s, duration_s, playing: Boolean(message.playing) };
  replayPlaying = Boolean(message.playing);
  ui.play.textContent = replayPlaying ? '❚❚ Pause' : '▶ Play';
  if (Number.isFinite(duration_s) && String(duration_s) !== ui.timeline.max) ui.timeline.max = String(duration_s);
  if (!timelineDragging && Number.isFinite(t_s)) ui.timeline.value = String(t_s);
  updateReplayTime(timelineDragging ? Number(ui.timeline.value) : t_s, duration_s);
  if (message.ended) onEnded('replay_stopped', 'replay ended: videt view has stopped');
}

function sendSeek() {
  seekTimer = null;
  send({ type: 'seek', t_s: Number(ui.timeline.value) });
  lastSeekSent_ms = performance.now();
}

// The bar's controls; ended(reason, text) is told when the player says it has stopped.
export function initReplay(ended) {
  onEnded = ended;
  ui.play.addEventListener('click', () => send({ type: replayPlaying ? 'pause' : 'play' }));
  ui.timeline.addEventListener('pointerdown', () => { timelineDragging = true; });
  ui.timeline.addEventListener('input', () => {
    updateReplayTime(Number(ui.timeline.value), Number(ui.timeline.max));
    const wait_ms = lastSeekSent_ms + SEEK_MIN_INTERVAL_MS - performance.now();
    if (wait_ms <= 0) sendSeek();
    else if (seekTimer === null) seekTimer = setTimeout(sendSeek, wait_ms);
  });
  ui.timeline.addEventListener('change', () => {
    if (seekTimer !== null) { clearTimeout(seekTimer); seekTimer = null; }
    sendSeek();
    timelineDragging = false;
  });
  window.addEventListener('pointerup', () => { timelineDragging = false; });
}
