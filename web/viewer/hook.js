// The test hook window.videtViewer, read by tests/browser/viewer_test.mjs (nothing on the page depends on it).
import { reliefHeightAt } from './state.js';

//   ready           true once the first frame has been drawn in 3D
//   hello           the hello message of the current connection (null before)
//   framesReceived  frame messages received (counted while paused too)
//   lastFrameIndex  the index of the newest frame message received (null before)
//   hapticReceived  haptic messages received
//   thimble         [x, y, z] mm of the thimble shown (null before the first haptic message)
//   thimbleT_s      the run's time of that haptic sample, s
//   paused          the view is frozen (Pause)
//   steerTarget     [x, y] mm of the last move message this page sent (null before)
//   steered         the newest haptic sample says a page has the finger
//   ended           {reason, text} once the server said the run (or the replay) has ended; null before
//   refused         true when the server refused this page (403: no valid token)
//   errors          what went wrong on this page (bad messages, decoding failures), as text
//   replay          the newest replay status {t_s, duration_s, playing} (null before; replay only)
//   grid            {frame, columns, rows, spacing_mm} of the frame the page holds (null before)
//   reliefHeightAt(x_mm, y_mm) -> {frame, height_mm}: the nearest grid point of the frame the
//     page holds (the one shown), as /api/relief computes it: i = round(x / spacing),
//     j = R - 1 - round(y / spacing), height_mm = q * height_per_unit; height_mm is null off
//     the grid or where there is no surface; null before the first frame.
export const hook = {
  ready: false, hello: null, framesReceived: 0, lastFrameIndex: null, hapticReceived: 0,
  thimble: null, thimbleT_s: null, paused: false, steerTarget: null, steered: false, replay: null, grid: null, errors: [], reliefHeightAt,
  ended: null, refused: false,
};
window.videtViewer = hook;
