// The haptic samples waiting to be shown: each message's samples spread over the time they span, so that the finger moves smoothly.

const MAX_PLAYBACK_SPREAD_S = 0.25; // the samples of one haptic message are shown over at most this long
const MAX_PLAYBACK_SAMPLES = 256;   // haptic samples waiting to be shown (the oldest go first)

const playback = [];                // {showAt_ms, sample}

// A haptic message carries the samples since the last one (about 80 ms of them): they are shown
// spread over the same time from their arrival (now_ms), one message interval late. Samples
// still waiting when the next message comes are due at once.
export function schedule(samples, now_ms) {
  if (samples.length === 0) return;
  const first_s = samples[0].t_s;
  for (const waiting of playback) waiting.showAt_ms = Math.min(waiting.showAt_ms, now_ms);
  for (const s of samples) {
    const offset_ms = 1000 * Math.min(MAX_PLAYBACK_SPREAD_S, Math.max(0, s.t_s - first_s));
    playback.push({ showAt_ms: now_ms + offset_ms, sample: s });
  }
  if (playback.length > MAX_PLAYBACK_SAMPLES) playback.splice(0, playback.length - MAX_PLAYBACK_SAMPLES);
}

// The newest haptic sample due by now_ms, taken off the queue (null: none due).
export function dueSample(now_ms) {
  let due = 0;
  while (due < playback.length && playback[due].showAt_ms <= now_ms) ++due;
  if (due === 0) return null;
  const sample = playback[due - 1].sample;
  playback.splice(0, due);
  return sample;
}
