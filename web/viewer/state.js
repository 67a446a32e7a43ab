// What the panels share: the connection's hello, the relief frame shown, the run's end; heights from that frame.
import { NO_SURFACE } from './protocol.js';

export const shared = {
  hello: null,       // the hello message of the current connection (null before)
  heldFrame: null,   // the frame shown (reliefHeightAt answers from it)
  runEnded: null,    // {reason, text} once the run (or replay) has ended
};

// The nearest grid point of the frame shown, as /api/relief computes it (docs/viewer.md).
export function reliefHeightAt(x_mm, y_mm) {
  const f = shared.heldFrame;
  if (!f) return null;
  const i = Math.round(x_mm / f.spacing_mm), j = f.rows - 1 - Math.round(y_mm / f.spacing_mm);
  if (!(i >= 0 && i < f.columns && j >= 0 && j < f.rows)) return { frame: f.index, height_mm: null };
  const q = f.heights[j * f.columns + i];
  return { frame: f.index, height_mm: q === NO_SURFACE ? null : q * f.heightPerUnit_mm };
}
