// videt's live viewer page: reads the WebSocket stream of docs/viewer.md and shows the left
// camera image, the colour disparity map, the bas-relief in 3D (three.js r111, global THREE)
// with the thimble, the proxy, the force and the wires, strip charts of the last seconds and
// the run's metrics; in replay a timeline; with --allow-control the page can steer the finger.
// Frame of the 3D scene = the relief frame of docs/relief.md: x right, y up, z toward the user, mm.
(() => {
  'use strict';

  // --- Protocol (docs/viewer.md) ------------------------------------------------------------
  const HEADER_BYTES = 16;
  const MAGIC = [0x56, 0x44, 0x54, 0x31];  // "VDT1"
  const KIND_HELLO = 1, KIND_FRAME = 2, KIND_HAPTIC = 3, KIND_METRICS = 4, KIND_REPLAY = 5, KIND_REJECTED = 6;
  const FLAG_DEFLATED = 1;
  const FRAME_FIXED_BYTES = 40;       // frame message: the fields before the left image
  const NO_SURFACE = 65535;           // relief height code: no surface at this grid point
  // Haptic sample: f64 t, 3 f32 thimble, 3 f32 proxy, f32 surface z, 3 f32 force (48 bytes),
  // 4 u8 flags (contact, safety hold, steered, 0), then K f32 tensions.
  const SAMPLE_FIXED_BYTES = 52;
  const CONTROL_MAX_BYTES = 1024;     // the server refuses longer control messages
  const MAX_PLAYBACK_SPREAD_S = 0.25; // the samples of one haptic message are shown over at most this long
  const MAX_PLAYBACK_SAMPLES = 256;   // haptic samples waiting to be shown (the oldest go first)

  // --- Presentation ---------------------------------------------------------------------------
  const CHART_WINDOW_S = 5;           // strip charts show this many seconds
  const HISTORY_CAPACITY = 4096;      // haptic samples kept for the charts (65 s at 62.5 Hz)
  const FORCE_ARROW_MM_PER_N = 10;
  const THIMBLE_RADIUS_MM = 3, PROXY_RADIUS_MM = 1.8;
  const MOVE_MIN_INTERVAL_MS = 1000 / 60;   // steering: at most ~60 move messages a second
  const SEEK_MIN_INTERVAL_MS = 100;         // timeline drag: at most 10 seeks a second
  // The 3D view and the images are drawn at most 30 times a second, the charts and the text
  // panels 20 times; with a software renderer 15 and 10 times. What changes with the frame and
  // haptic messages changes in the animation frame callback: one composited page per frame drawn.
  const RENDER_MIN_INTERVAL_MS = 1000 / 30, SOFTWARE_RENDER_MIN_INTERVAL_MS = 1000 / 15;
  const CHART_MIN_INTERVAL_MS = 1000 / 20, SOFTWARE_CHART_MIN_INTERVAL_MS = 1000 / 10;
  const RECONNECT_FIRST_MS = 500, RECONNECT_MAX_MS = 8000;
  const STEERED_BAND = 'rgba(230, 180, 80, 0.16)';  // charts: the spans where a page had the finger
  // What the run's end_reason (the final metrics, docs/viewer.md) means, for the connection status.
  const END_REASONS = {
    time: 'its time ran out', interrupted: 'interrupted', source_ended: 'its source ended', error: 'an error',
    device_lost: 'the device was lost', emergency_stop: 'the emergency stop', ended: 'ended',
  };
  // The token the page was loaded with (the URL videt printed: /?token=…), passed on to the
  // WebSocket and the API; the server's cookie carries it too (docs/viewer.md).
  const TOKEN_QUERY = (() => {
    const token = new URLSearchParams(location.search).get('token');
    return token ? `?token=${encodeURIComponent(token)}` : '';
  })();
  const LITTLE_ENDIAN = new Uint8Array(new Uint16Array([1]).buffer)[0] === 1;

  // Test hook (tests/browser/viewer_test.mjs reads it; nothing on the page depends on it):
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
  const hook = {
    ready: false, hello: null, framesReceived: 0, lastFrameIndex: null, hapticReceived: 0,
    thimble: null, thimbleT_s: null, paused: false, steerTarget: null, steered: false, replay: null, grid: null, errors: [], reliefHeightAt,
    ended: null, refused: false,
  };
  window.videtViewer = hook;

  const $ = (id) => document.getElementById(id);
  const ui = {
    connection: $('connection'), mode: $('mode'), deviceName: $('device-name'),
    framesReceived: $('frames-received'), framesMissed: $('frames-missed'), pause: $('pause'),
    texture: $('texture'), steering: $('steering'), take: $('take'), release: $('release'),
    steerHint: $('steer-hint'), steeredBadge: $('steered-badge'), scene: $('scene'), leftImage: $('left-image'),
    disparityImage: $('disparity-image'), frameInfo: $('frame-info'), metrics: $('metrics'),
    finger: $('finger'), tensionLegend: $('tension-legend'), tensionLimits: $('tension-limits'), chartTension: $('chart-tension'),
    chartForce: $('chart-force'), chartZ: $('chart-z'), replay: $('replay'), play: $('play'),
    timeline: $('timeline'), replayTime: $('replay-time'), log: $('log'),
  };

  // --- Colour maps ------------------------------------------------------------------------------
  // Turbo (Mikhailov 2019), polynomial approximation: t in [0, 1] -> [r, g, b] in [0, 1].
  function turbo(t) {
    const x = Math.min(1, Math.max(0, t));
    const r = 0.13572138 + x * (4.61539260 + x * (-42.66032258 + x * (132.13108234 + x * (-152.94239396 + x * 59.28637943))));
    const g = 0.09140261 + x * (2.19418839 + x * (4.84296658 + x * (-14.18503333 + x * (4.27729857 + x * 2.82956604))));
    const b = 0.10667330 + x * (12.64194608 + x * (-60.58204836 + x * (110.36276771 + x * (-89.90310912 + x * 27.34824973))));
    return [Math.min(1, Math.max(0, r)), Math.min(1, Math.max(0, g)), Math.min(1, Math.max(0, b))];
  }
  // Disparity code v (0..255) -> RGBA bytes; v = 0 (no disparity) is black.
  const DISPARITY_RGBA = new Uint8ClampedArray(256 * 4);
  // Relief height share (256 steps) -> RGB in [0, 1] for the mesh's vertex colours.
  const HEIGHT_RGB = new Float32Array(256 * 3);
  for (let v = 0; v < 256; ++v) {
    const c = turbo(v / 255);
    DISPARITY_RGBA.set(v === 0 ? [0, 0, 0, 255] : [c[0] * 255, c[1] * 255, c[2] * 255, 255], v * 4);
    HEIGHT_RGB.set(c, v * 3);
  }
  // Wire tension -> CSS / three.js colour: blue at tension_min_n, red at tension_max_n.
  function tensionRgb(tension_n, min_n, max_n) {
    const t = Math.min(1, Math.max(0, (tension_n - min_n) / Math.max(1e-9, max_n - min_n)));
    return [0.35 + 0.65 * t, 0.65 * (1 - t) + 0.25 * t, 1.0 * (1 - t) + 0.2 * t];
  }
  const cssRgb = (c) => `rgb(${Math.round(c[0] * 255)},${Math.round(c[1] * 255)},${Math.round(c[2] * 255)})`;
  const WIRE_CHART_COLOURS = ['#5fb3ff', '#f0685f', '#58c47c', '#e6b450', '#c792ea', '#4dd0e1', '#ff9e64', '#a3be8c'];

  // --- State --------------------------------------------------------------------------------------
  let socket = null;
  let reconnectDelay_ms = RECONNECT_FIRST_MS;
  let messageChain = Promise.resolve();     // messages are handled one after another, in order
  const lastSequence = new Map();           // kind -> last sequence number seen this connection
  let framesMissed = 0;                      // frame messages the server made that this page never got
  let hello = null;
  let latestFrame = null;                   // the newest parsed frame (not yet shown when paused)
  let heldFrame = null;                     // the frame shown (reliefHeightAt answers from it)
  let frameDirty = false;
  let latestSample = null;                  // the haptic sample shown
  let hapticDirty = false;
  const playback = [];                      // haptic samples waiting to be shown: {showAt_ms, sample}
  let latestMetrics = null, metricsDirty = false;
  let paused = false;
  let steering = false;                     // this page has taken the finger
  let steerTarget = null, lastMoveSent_ms = -Infinity, moveTimer = null;
  let seekTimer = null, lastSeekSent_ms = -Infinity, timelineDragging = false;
  let replayPlaying = false;
  let runEnded = null;                      // {reason, text} once the run (or replay) has ended
  let everOpened = false;                   // some connection of this page was accepted

  // --- Connection ---------------------------------------------------------------------------------
  // A connection that closes while the run goes on is tried again; one that closes after the
  // server said the run has ended is not (the page shows the run as ended); one the server refused
  // outright (403: the page was not opened from the URL with the token) says so and stops.
  function connect() {
    setConnection('connecting', 'connecting');
    const scheme = location.protocol === 'https:' ? 'wss' : 'ws';
    const ws = new WebSocket(`${scheme}://${location.host}/ws${TOKEN_QUERY}`);
    ws.binaryType = 'arraybuffer';
    socket = ws;
    let opened = false;
    ws.onopen = () => {
      opened = true;
      everOpened = true;
      setConnection('open', 'connected');
    };
    ws.onmessage = (event) => {
      const data = event.data;
      messageChain = messageChain.then(() => handleMessage(data)).catch(reportError);
    };
    ws.onclose = () => {
      if (socket !== ws) return;
      socket = null;
      setSteering(false);
      // The messages already received are handled first: the last may be the run's end.
      messageChain = messageChain.then(() => afterClose(opened)).catch(reportError);
    };
  }

  async function afterClose(opened) {
    if (runEnded) {
      setConnection('ended', `${runEnded.text}; the server has closed`);
      return;
    }
    if (!opened && await refusedByServer()) {
      hook.refused = true;
      setConnection('refused', 'refused (403)');
      showLog('the viewer refused this page: open it from the URL videt printed, with its ?token=…', true);
      return;
    }
    const delay_ms = reconnectDelay_ms;
    reconnectDelay_ms = Math.min(RECONNECT_MAX_MS, reconnectDelay_ms * 2);
    setConnection('closed', `closed, retrying in ${(delay_ms / 1000).toFixed(1)} s`);
    setTimeout(connect, delay_ms);
  }

  // A WebSocket refused at its handshake shows the page nothing but a close: the same request
  // made over HTTP says whether the server refuses this page (403) or is just not there.
  async function refusedByServer() {
    try {
      const response = await fetch(`/api/state${TOKEN_QUERY}`, { cache: 'no-store' });
      return response.status === 403;
    } catch {
      return false;  // no answer: the server is gone or unreachable, not refusing
    }
  }

  // The server said the run has ended (live: the final metrics; replay: the player stopped).
  function markEnded(reason, text) {
    if (runEnded) return;
    runEnded = { reason, text };
    hook.ended = { reason, text };
    setSteering(false);
    ui.play.disabled = true;
    ui.timeline.disabled = true;
    setConnection('ended', text);
    showLog(`${text}: nothing more will come`, false);
  }

  function setConnection(state, text) {
    ui.connection.textContent = text;
    ui.connection.className = `status status-${state}`;
  }

  function send(message) {
    if (!socket || socket.readyState !== WebSocket.OPEN) return false;
    const text = JSON.stringify(message);
    if (text.length > CONTROL_MAX_BYTES) return false;
    socket.send(text);
    return true;
  }

  function reportError(error) {
    const text = String(error && error.message ? error.message : error);
    hook.errors.push(text);
    showLog(`error: ${text}`, true);
  }

  function showLog(text, isError) {
    const time = new Date().toLocaleTimeString();
    ui.log.textContent = `${time} ${text}`;
    ui.log.className = isError ? 'log log-error' : 'log';
  }

  // --- Messages -----------------------------------------------------------------------------------
  async function inflate(bytes) {
    const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream('deflate'));
    return new Response(stream).arrayBuffer();
  }

  async function handleMessage(data) {
    if (!(data instanceof ArrayBuffer)) throw new Error('text message from the server (only binary frames are expected)');
    if (data.byteLength < HEADER_BYTES) throw new Error(`message of ${data.byteLength} bytes, shorter than its header`);
    const bytes = new Uint8Array(data);
    for (let i = 0; i < 4; ++i) if (bytes[i] !== MAGIC[i]) throw new Error('message without the VDT1 magic');
    const view = new DataView(data);
    const kind = view.getUint8(4), flags = view.getUint8(5);
    if (runEnded) return;  // (after the end nothing changes what the page shows)
    const length = view.getUint32(8, true), sequence = view.getUint32(12, true);
    if (length !== data.byteLength - HEADER_BYTES)
      throw new Error(`kind ${kind}: header says ${length} payload bytes, ${data.byteLength - HEADER_BYTES} came`);
    const raw = new Uint8Array(data, HEADER_BYTES, length);
    const payload = (flags & FLAG_DEFLATED) ? await inflate(raw) : data.slice(HEADER_BYTES);
    if (kind === KIND_HELLO) lastSequence.clear();
    noteSequence(kind, sequence);
    switch (kind) {
      case KIND_HELLO: onHello(parseJson(payload, 'hello')); break;
      case KIND_FRAME: onFrame(parseFrame(payload)); send({ type: 'ack' }); break;  // flow control (docs/viewer.md)
      case KIND_HAPTIC: onHaptic(parseHaptic(payload)); break;
      case KIND_METRICS: onMetrics(parseJson(payload, 'metrics')); break;
      case KIND_REPLAY: onReplay(parseJson(payload, 'replay')); break;
      case KIND_REJECTED: onRejected(parseJson(payload, 'rejected')); break;
      default: throw new Error(`unknown message kind ${kind}`);
    }
  }

  // Gaps in a kind's sequence numbers are messages the server made that this page missed.
  function noteSequence(kind, sequence) {
    const last = lastSequence.get(kind);
    if (kind === KIND_FRAME && last !== undefined && sequence > last + 1) framesMissed += sequence - last - 1;
    lastSequence.set(kind, sequence);
  }

  function parseJson(buffer, what) {
    try {
      return JSON.parse(new TextDecoder().decode(buffer));
    } catch (error) {
      throw new Error(`${what} message is not JSON: ${error.message}`);
    }
  }

  function parseFrame(buffer) {
    if (buffer.byteLength < FRAME_FIXED_BYTES) throw new Error(`frame message of ${buffer.byteLength} bytes`);
    const v = new DataView(buffer);
    const frame = {
      index: Number(v.getBigInt64(0, true)),
      capture_s: v.getFloat64(8, true),
      imageWidth: v.getUint16(16, true), imageHeight: v.getUint16(18, true),
      columns: v.getUint16(20, true), rows: v.getUint16(22, true),
      spacing_mm: v.getFloat32(24, true),
      heightPerUnit_mm: v.getFloat32(28, true),
      disparityPerUnit_px: v.getFloat32(32, true),
      hasImage: v.getUint8(36) === 1,
    };
    const imagePixels = frame.imageWidth * frame.imageHeight, gridPoints = frame.columns * frame.rows;
    const expected = FRAME_FIXED_BYTES + 2 * imagePixels + 2 * gridPoints;
    if (buffer.byteLength !== expected)
      throw new Error(`frame ${frame.index}: ${buffer.byteLength} bytes, its sizes make ${expected}`);
    if (frame.columns < 2 || frame.rows < 2 || !(frame.spacing_mm > 0))
      throw new Error(`frame ${frame.index}: relief grid ${frame.columns} x ${frame.rows} at ${frame.spacing_mm} mm`);
    frame.left = new Uint8Array(buffer, FRAME_FIXED_BYTES, imagePixels);
    frame.disparity = new Uint8Array(buffer, FRAME_FIXED_BYTES + imagePixels, imagePixels);
    const heightsOffset = FRAME_FIXED_BYTES + 2 * imagePixels;  // even: a Uint16Array may view it
    if (LITTLE_ENDIAN) {
      frame.heights = new Uint16Array(buffer, heightsOffset, gridPoints);
    } else {
      frame.heights = new Uint16Array(gridPoints);
      for (let k = 0; k < gridPoints; ++k) frame.heights[k] = v.getUint16(heightsOffset + 2 * k, true);
    }
    return frame;
  }

  function parseHaptic(buffer) {
    const v = new DataView(buffer);
    if (buffer.byteLength < 4) throw new Error(`haptic message of ${buffer.byteLength} bytes`);
    const wires = v.getUint16(0, true), count = v.getUint16(2, true);
    const stride = SAMPLE_FIXED_BYTES + 4 * wires;
    if (buffer.byteLength !== 4 + count * stride)
      throw new Error(`haptic message: ${buffer.byteLength} bytes for ${count} samples of ${wires} wires (${stride} bytes each)`);
    const samples = [];
    for (let n = 0, o = 4; n < count; ++n, o += stride) {
      const f = (k) => v.getFloat32(o + 8 + 4 * k, true);
      const tensions_n = new Array(wires);
      for (let k = 0; k < wires; ++k) tensions_n[k] = v.getFloat32(o + SAMPLE_FIXED_BYTES + 4 * k, true);
      samples.push({
        t_s: v.getFloat64(o, true),
        thimble_mm: [f(0), f(1), f(2)], proxy_mm: [f(3), f(4), f(5)], surfaceZ_mm: f(6),
        force_n: [f(7), f(8), f(9)],
        contact: v.getUint8(o + 48) !== 0, safetyHold: v.getUint8(o + 49) !== 0, steered: v.getUint8(o + 50) !== 0,
        tensions_n,
      });
    }
    return samples;
  }

  function onHello(message) {
    hello = message;
    hook.hello = message;
    reconnectDelay_ms = RECONNECT_FIRST_MS;
    const device = message.device || {};
    ui.mode.textContent = message.mode === 'replay' ? 'replay' : 'live';
    ui.deviceName.textContent = device.name ? `${device.name}, ${device.wires} wire${device.wires === 1 ? '' : 's'}` : '';
    const replay = message.mode === 'replay';
    ui.replay.hidden = !replay;
    if (replay) {
      ui.timeline.max = String(Math.max(0, Number(message.duration_s) || 0));
      updateReplayTime(Number(ui.timeline.value) || 0, Number(message.duration_s) || 0);
    }
    ui.steering.hidden = !(message.control_allowed && !replay);
    ui.steeredBadge.textContent = replay ? 'a page had the finger' : 'a page has the finger';
    setSteering(false);
    history.reset(Number(device.wires) || 0);
    buildLegend(device);
    scene3d.setDevice(device);
    cameraPlaced = false;
  }

  function onFrame(frame) {
    ++hook.framesReceived;
    hook.lastFrameIndex = frame.index;
    countersDirty = true;
    latestFrame = frame;
    frameDirty = true;
  }

  // A haptic message carries the samples since the last one (about 80 ms of them): they are shown
  // spread over the same time from their arrival, so that the finger moves smoothly, one message
  // interval late. Samples still waiting when the next message comes are due at once.
  function onHaptic(samples) {
    ++hook.hapticReceived;
    for (const s of samples) history.push(s);
    if (samples.length === 0) return;
    const now_ms = performance.now(), first_s = samples[0].t_s;
    for (const waiting of playback) waiting.showAt_ms = Math.min(waiting.showAt_ms, now_ms);
    for (const s of samples) {
      const offset_ms = 1000 * Math.min(MAX_PLAYBACK_SPREAD_S, Math.max(0, s.t_s - first_s));
      playback.push({ showAt_ms: now_ms + offset_ms, sample: s });
    }
    if (playback.length > MAX_PLAYBACK_SAMPLES) playback.splice(0, playback.length - MAX_PLAYBACK_SAMPLES);
  }

  // The newest haptic sample due by now_ms, taken off the playback queue (null: none due).
  function dueSample(now_ms) {
    let due = 0;
    while (due < playback.length && playback[due].showAt_ms <= now_ms) ++due;
    if (due === 0) return null;
    const sample = playback[due - 1].sample;
    playback.splice(0, due);
    return sample;
  }

  function onMetrics(message) {
    latestMetrics = message;
    metricsDirty = true;
    // A run's last metrics carry its end_reason (the live ones say "running"); a replay's are
    // the recording's own, whose run ended long ago.
    const reason = message.end_reason;
    if (hello && hello.mode !== 'replay' && typeof reason === 'string' && reason !== '' && reason !== 'running') {
      markEnded(reason, `run ended: ${END_REASONS[reason] || reason}`);
    }
  }

  function onReplay(message) {
    const t_s = Number(message.t_s), duration_s = Number(message.duration_s);
    hook.replay = { t_s, duration_s, playing: Boolean(message.playing) };
    replayPlaying = Boolean(message.playing);
    ui.play.textContent = replayPlaying ? '❚❚ Pause' : '▶ Play';
    if (Number.isFinite(duration_s) && String(duration_s) !== ui.timeline.max) ui.timeline.max = String(duration_s);
    if (!timelineDragging && Number.isFinite(t_s)) ui.timeline.value = String(t_s);
    updateReplayTime(timelineDragging ? Number(ui.timeline.value) : t_s, duration_s);
    if (message.ended) markEnded('replay_stopped', 'replay ended: videt view has stopped');
  }

  function updateReplayTime(t_s, duration_s) {
    const fmt = (x) => (Number.isFinite(x) ? x : 0).toFixed(2);
    ui.replayTime.textContent = `${fmt(t_s)} / ${fmt(duration_s)} s`;
  }

  function onRejected(message) {
    showLog(`the server refused a control message: ${message.reason || 'no reason given'}`, false);
  }

  // --- The relief frame the page holds ------------------------------------------------------------
  function reliefHeightAt(x_mm, y_mm) {
    const f = heldFrame;
    if (!f) return null;
    const i = Math.round(x_mm / f.spacing_mm), j = f.rows - 1 - Math.round(y_mm / f.spacing_mm);
    if (!(i >= 0 && i < f.columns && j >= 0 && j < f.rows)) return { frame: f.index, height_mm: null };
    const q = f.heights[j * f.columns + i];
    return { frame: f.index, height_mm: q === NO_SURFACE ? null : q * f.heightPerUnit_mm };
  }

  // --- Images (2D canvases) -----------------------------------------------------------------------
  const imageBuffers = new Map();  // canvas -> ImageData, reused while the size is unchanged
  function imageDataFor(canvas, width, height) {
    let image = imageBuffers.get(canvas);
    if (!image || image.width !== width || image.height !== height) {
      canvas.width = width;
      canvas.height = height;
      image = canvas.getContext('2d').createImageData(width, height);
      imageBuffers.set(canvas, image);
    }
    return image;
  }

  function drawImages(frame) {
    const w = frame.imageWidth, h = frame.imageHeight;
    if (w === 0 || h === 0) return;
    const left = imageDataFor(ui.leftImage, w, h), leftRgba = left.data;
    const disparity = imageDataFor(ui.disparityImage, w, h), disparityRgba = disparity.data;
    for (let p = 0, o = 0; p < w * h; ++p, o += 4) {
      const g = frame.hasImage ? frame.left[p] : 0;
      leftRgba[o] = g; leftRgba[o + 1] = g; leftRgba[o + 2] = g; leftRgba[o + 3] = 255;
      const c = frame.disparity[p] * 4;
      disparityRgba[o] = DISPARITY_RGBA[c]; disparityRgba[o + 1] = DISPARITY_RGBA[c + 1];
      disparityRgba[o + 2] = DISPARITY_RGBA[c + 2]; disparityRgba[o + 3] = 255;
    }
    ui.leftImage.getContext('2d').putImageData(left, 0, 0);
    ui.disparityImage.getContext('2d').putImageData(disparity, 0, 0);
    const imageNote = frame.hasImage ? '' : ' (recorded without images)';
    ui.frameInfo.textContent = `frame ${frame.index} at ${frame.capture_s.toFixed(2)} s: ${w}×${h} image${imageNote}, ` +
      `${frame.columns}×${frame.rows} relief at ${frame.spacing_mm.toFixed(2)} mm, disparity ${frame.disparityPerUnit_px.toFixed(3)} px per level`;
  }

  // --- 3D scene -----------------------------------------------------------------------------------
  let cameraPlaced = false;  // the camera is placed on the first frame after each hello
  // Software WebGL (SwiftShader, llvmpipe: a machine without a GPU) draws a multisampled picture
  // at a fraction of the speed: there the view is drawn without antialiasing, less often.
  const softwareRenderer = (() => {
    const gl = document.createElement('canvas').getContext('webgl');
    const info = gl && gl.getExtension('WEBGL_debug_renderer_info');
    const name = info ? String(gl.getParameter(info.UNMASKED_RENDERER_WEBGL)) : '';
    return /swiftshader|llvmpipe|softpipe|software/i.test(name);
  })();
  const renderInterval_ms = softwareRenderer ? SOFTWARE_RENDER_MIN_INTERVAL_MS : RENDER_MIN_INTERVAL_MS;
  const chartInterval_ms = softwareRenderer ? SOFTWARE_CHART_MIN_INTERVAL_MS : CHART_MIN_INTERVAL_MS;

  const scene3d = (() => {
    const renderer = new THREE.WebGLRenderer({ antialias: !softwareRenderer });
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    ui.scene.appendChild(renderer.domElement);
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

    // The relief: a grid mesh, its attributes reallocated only when the grid size changes.
    const reliefGeometry = new THREE.BufferGeometry();
    const heightMaterial = new THREE.MeshLambertMaterial({ vertexColors: THREE.VertexColors, side: THREE.DoubleSide });
    const imageMaterial = new THREE.MeshLambertMaterial({ color: 0xffffff, side: THREE.DoubleSide });
    const reliefMesh = new THREE.Mesh(reliefGeometry, heightMaterial);
    reliefMesh.visible = false;
    scene.add(reliefMesh);
    let grid = null;  // {columns, rows, spacing_mm, imageWidth, imageHeight, positions, normals, colours, uvs, index, triangleIndices}
    let imageTexture = null;

    // The finger.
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

    const raycaster = new THREE.Raycaster();
    const pointer = new THREE.Vector2();
    const hits = [];
    let drewFrame = false;  // a frame has been put on the mesh since the last render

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
      viewDirty = true;
    }

    function allocateGrid(frame) {
      const columns = frame.columns, rows = frame.rows, points = columns * rows;
      const cells = (columns - 1) * (rows - 1);
      const IndexArray = points > 65535 ? Uint32Array : Uint16Array;
      grid = {
        columns, rows, spacing_mm: NaN, imageWidth: -1, imageHeight: -1,
        positions: new THREE.BufferAttribute(new Float32Array(points * 3), 3).setUsage(THREE.DynamicDrawUsage),
        normals: new THREE.BufferAttribute(new Float32Array(points * 3), 3).setUsage(THREE.DynamicDrawUsage),
        colours: new THREE.BufferAttribute(new Float32Array(points * 3), 3).setUsage(THREE.DynamicDrawUsage),
        uvs: new THREE.BufferAttribute(new Float32Array(points * 2), 2),
        index: new THREE.BufferAttribute(new IndexArray(cells * 6), 1).setUsage(THREE.DynamicDrawUsage),
        triangleIndices: 0,
      };
      reliefGeometry.setAttribute('position', grid.positions);
      reliefGeometry.setAttribute('normal', grid.normals);
      reliefGeometry.setAttribute('color', grid.colours);
      reliefGeometry.setAttribute('uv', grid.uvs);
      reliefGeometry.setIndex(grid.index);
    }

    // x, y of every grid point (they change only with the spacing).
    function layGrid(frame) {
      const p = grid.positions.array;
      for (let j = 0; j < grid.rows; ++j) {
        for (let i = 0; i < grid.columns; ++i) {
          const k = (j * grid.columns + i) * 3;
          p[k] = i * frame.spacing_mm;
          p[k + 1] = (grid.rows - 1 - j) * frame.spacing_mm;
        }
      }
      grid.spacing_mm = frame.spacing_mm;
    }

    // Texture coordinates: grid point (i, j) samples the image at the same place (both are the
    // same view, downsampled by their own steps).
    function layTextureCoordinates(frame) {
      const uv = grid.uvs.array;
      const w = frame.imageWidth, h = frame.imageHeight;
      const stepX = w / grid.columns, stepY = h / grid.rows;
      for (let j = 0; j < grid.rows; ++j) {
        for (let i = 0; i < grid.columns; ++i) {
          const k = (j * grid.columns + i) * 2;
          uv[k] = (i * stepX + 0.5) / w;
          uv[k + 1] = (j * stepY + 0.5) / h;
        }
      }
      grid.uvs.needsUpdate = true;
      grid.imageWidth = w;
      grid.imageHeight = h;
    }

    function updateTexture(frame) {
      const w = frame.imageWidth, h = frame.imageHeight;
      if (!frame.hasImage || w === 0 || h === 0) return false;
      if (!imageTexture || imageTexture.image.width !== w || imageTexture.image.height !== h) {
        if (imageTexture) imageTexture.dispose();
        imageTexture = new THREE.DataTexture(new Uint8Array(w * h), w, h, THREE.LuminanceFormat);
        imageTexture.magFilter = THREE.LinearFilter;
        imageTexture.minFilter = THREE.LinearFilter;
        imageMaterial.map = imageTexture;
        imageMaterial.needsUpdate = true;
      }
      imageTexture.image.data.set(frame.left);
      imageTexture.needsUpdate = true;
      return true;
    }

    function showFrame(frame, reliefHeight_mm, textured) {
      if (!grid || grid.columns !== frame.columns || grid.rows !== frame.rows) allocateGrid(frame);
      if (grid.spacing_mm !== frame.spacing_mm) layGrid(frame);
      if (grid.imageWidth !== frame.imageWidth || grid.imageHeight !== frame.imageHeight) layTextureCoordinates(frame);
      const columns = grid.columns, rows = grid.rows, q = frame.heights, unit_mm = frame.heightPerUnit_mm;
      const p = grid.positions.array, n = grid.normals.array, c = grid.colours.array, index = grid.index.array;
      const colourScale = 255 / Math.max(1e-6, reliefHeight_mm);
      for (let k = 0; k < columns * rows; ++k) {
        const valid = q[k] !== NO_SURFACE;
        const z_mm = valid ? q[k] * unit_mm : 0;
        p[k * 3 + 2] = z_mm;
        const shade = valid ? Math.min(255, Math.max(0, Math.round(z_mm * colourScale))) * 3 : 0;
        c[k * 3] = HEIGHT_RGB[shade]; c[k * 3 + 1] = HEIGHT_RGB[shade + 1]; c[k * 3 + 2] = HEIGHT_RGB[shade + 2];
      }
      // Normals from central differences over the neighbours with a surface (a missing one, or
      // one past the edge, counts at the point's own height).
      const s2 = 2 * frame.spacing_mm;
      const zAt = (k, neighbour) => (q[neighbour] === NO_SURFACE ? p[k * 3 + 2] : p[neighbour * 3 + 2]);
      for (let j = 0; j < rows; ++j) {
        for (let i = 0; i < columns; ++i) {
          const k = j * columns + i;
          const right = i + 1 < columns ? zAt(k, k + 1) : p[k * 3 + 2];
          const left = i > 0 ? zAt(k, k - 1) : p[k * 3 + 2];
          const up = j > 0 ? zAt(k, k - columns) : p[k * 3 + 2];  // row j - 1 lies higher in y
          const down = j + 1 < rows ? zAt(k, k + columns) : p[k * 3 + 2];
          const dzdx = (right - left) / s2, dzdy = (up - down) / s2;
          const inv = 1 / Math.sqrt(dzdx * dzdx + dzdy * dzdy + 1);
          n[k * 3] = -dzdx * inv; n[k * 3 + 1] = -dzdy * inv; n[k * 3 + 2] = inv;
        }
      }
      // Two triangles per cell whose four corners have a surface, split along the top-left ->
      // bottom-right diagonal, counter-clockwise seen from +z (docs/relief.md).
      let m = 0;
      for (let j = 0; j + 1 < rows; ++j) {
        for (let i = 0; i + 1 < columns; ++i) {
          const tl = j * columns + i, tr = tl + 1, bl = tl + columns, br = bl + 1;
          if (q[tl] === NO_SURFACE || q[tr] === NO_SURFACE || q[bl] === NO_SURFACE || q[br] === NO_SURFACE) continue;
          index[m++] = tl; index[m++] = br; index[m++] = tr;
          index[m++] = tl; index[m++] = bl; index[m++] = br;
        }
      }
      if (m < grid.triangleIndices) index.fill(0, m, grid.triangleIndices);  // nothing stale past the draw range
      grid.triangleIndices = m;
      reliefGeometry.setDrawRange(0, m);
      grid.positions.needsUpdate = true;
      grid.normals.needsUpdate = true;
      grid.colours.needsUpdate = true;
      grid.index.needsUpdate = true;
      reliefGeometry.computeBoundingSphere();
      const hasTexture = updateTexture(frame);
      reliefMesh.material = textured && hasTexture ? imageMaterial : heightMaterial;
      reliefMesh.visible = true;
      drewFrame = true;
      viewDirty = true;
    }

    function setTextured(textured) {
      reliefMesh.material = textured && imageTexture && heldFrame && heldFrame.hasImage ? imageMaterial : heightMaterial;
      viewDirty = true;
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
      viewDirty = true;
    }

    const dir = new THREE.Vector3();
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
      viewDirty = true;
    }

    function showSteerTarget(x_mm, y_mm) {
      const h = heldFrame ? reliefHeightAt(x_mm, y_mm) : null;
      steerMarker.visible = x_mm !== null;
      if (steerMarker.visible) steerMarker.position.set(x_mm, y_mm, (h && h.height_mm !== null ? h.height_mm : 0) + 0.5);
      viewDirty = true;
    }

    // The relief point under the pointer (client coordinates), or null.
    function pick(clientX, clientY) {
      if (!reliefMesh.visible) return null;
      const rect = renderer.domElement.getBoundingClientRect();
      pointer.set(((clientX - rect.left) / rect.width) * 2 - 1, -((clientY - rect.top) / rect.height) * 2 + 1);
      raycaster.setFromCamera(pointer, camera);
      hits.length = 0;
      raycaster.intersectObject(reliefMesh, false, hits);
      return hits.length > 0 ? hits[0].point : null;
    }

    function resize() {
      const w = ui.scene.clientWidth, h = ui.scene.clientHeight;
      if (w === 0 || h === 0) return;
      renderer.setSize(w, h, false);
      camera.aspect = w / h;
      camera.updateProjectionMatrix();
      viewDirty = true;
    }
    new ResizeObserver(resize).observe(ui.scene);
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

    function setSteeringControls(on) {
      controls.enableRotate = !on;
      if (!on) steerMarker.visible = false;
      viewDirty = true;
    }

    return { setDevice, showFrame, setTextured, placeCamera, showSample, showSteerTarget, pick, render,
      setSteeringControls, canvas: renderer.domElement };
  })();

  // --- Strip charts ---------------------------------------------------------------------------------
  // The haptic samples of the last seconds, in a ring of fixed size.
  const history = (() => {
    let wires = 0, start = 0, size = 0;
    let t_s = new Float64Array(HISTORY_CAPACITY), force_n = new Float32Array(HISTORY_CAPACITY);
    let z_mm = new Float32Array(HISTORY_CAPACITY), surfaceZ_mm = new Float32Array(HISTORY_CAPACITY);
    const steered = new Uint8Array(HISTORY_CAPACITY);
    let tensions_n = new Float32Array(0);
    return {
      get wires() { return wires; },
      get size() { return size; },
      reset(wireCount) {
        wires = wireCount; start = 0; size = 0;
        if (tensions_n.length !== HISTORY_CAPACITY * wires) tensions_n = new Float32Array(HISTORY_CAPACITY * wires);
      },
      push(sample) {
        if (sample.tensions_n.length !== wires) this.reset(sample.tensions_n.length);
        // A jump back in time (a seek in replay) or over a gap starts the charts again.
        if (size > 0) {
          const last_s = t_s[(start + size - 1) % HISTORY_CAPACITY];
          if (sample.t_s < last_s || sample.t_s - last_s > CHART_WINDOW_S) { start = 0; size = 0; }
        }
        const k = (start + size) % HISTORY_CAPACITY;
        if (size < HISTORY_CAPACITY) ++size; else start = (start + 1) % HISTORY_CAPACITY;
        const f = sample.force_n;
        t_s[k] = sample.t_s;
        force_n[k] = Math.hypot(f[0], f[1], f[2]);
        z_mm[k] = sample.thimble_mm[2];
        surfaceZ_mm[k] = sample.surfaceZ_mm;
        steered[k] = sample.steered ? 1 : 0;
        for (let w = 0; w < wires; ++w) tensions_n[k * wires + w] = sample.tensions_n[w];
      },
      // Sample n (0 = oldest kept) of a series.
      t(n) { return t_s[(start + n) % HISTORY_CAPACITY]; },
      force(n) { return force_n[(start + n) % HISTORY_CAPACITY]; },
      z(n) { return z_mm[(start + n) % HISTORY_CAPACITY]; },
      surfaceZ(n) { return surfaceZ_mm[(start + n) % HISTORY_CAPACITY]; },
      steered(n) { return steered[(start + n) % HISTORY_CAPACITY] === 1; },
      tension(n, w) { return tensions_n[((start + n) % HISTORY_CAPACITY) * wires + w]; },
    };
  })();

  function buildLegend(device) {
    ui.tensionLegend.textContent = '';
    const wires = Number(device.wires) || 0;
    for (let w = 0; w < wires; ++w) {
      const span = document.createElement('span');
      span.style.color = WIRE_CHART_COLOURS[w % WIRE_CHART_COLOURS.length];
      span.textContent = `wire ${w + 1}`;
      ui.tensionLegend.appendChild(span);
    }
    const min_n = Number(device.tension_min_n), max_n = Number(device.tension_max_n);
    ui.tensionLimits.textContent = Number.isFinite(min_n) && Number.isFinite(max_n)
      ? `limits ${min_n} – ${max_n} N (dashed where on the scale)` : '';
  }

  // Sizes a chart canvas's drawing buffer to its CSS box; returns its 2D context in CSS pixels.
  function chartContext(canvas) {
    const ratio = window.devicePixelRatio || 1;
    const w = Math.max(1, Math.round(canvas.clientWidth * ratio)), h = Math.max(1, Math.round(canvas.clientHeight * ratio));
    if (canvas.width !== w || canvas.height !== h) { canvas.width = w; canvas.height = h; }
    const ctx = canvas.getContext('2d');
    ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
    ctx.clearRect(0, 0, canvas.clientWidth, canvas.clientHeight);
    return ctx;
  }

  // One chart: series of (t, value) over the last CHART_WINDOW_S, y in [lo, hi], dashed limits.
  function drawChart(canvas, series, lo, hi, limits) {
    const ctx = chartContext(canvas);
    const w = canvas.clientWidth, h = canvas.clientHeight, left = 40, right = 6, top = 6, bottom = 14;
    const n = history.size;
    const tEnd_s = n > 0 ? history.t(n - 1) : 0, tStart_s = tEnd_s - CHART_WINDOW_S;
    const x = (t) => left + (t - tStart_s) / CHART_WINDOW_S * (w - left - right);
    const y = (value) => top + (1 - (value - lo) / (hi - lo)) * (h - top - bottom);
    // Who had the finger: a band behind the spans where a page steered it.
    ctx.fillStyle = STEERED_BAND;
    for (let k = 0; k < n; ++k) {
      if (!history.steered(k)) continue;
      let end = k;
      while (end + 1 < n && history.steered(end + 1)) ++end;
      const t0 = Math.max(tStart_s, history.t(k)), t1 = end + 1 < n ? history.t(end + 1) : tEnd_s;
      if (t1 >= tStart_s) ctx.fillRect(x(t0), top, Math.max(1, x(t1) - x(t0)), h - top - bottom);
      k = end;
    }
    ctx.font = '10px system-ui, sans-serif';
    ctx.fillStyle = '#8a93a3';
    ctx.strokeStyle = '#262b34';
    ctx.lineWidth = 1;
    for (let s = Math.ceil(tStart_s); s <= tEnd_s; ++s) {  // one line a second
      ctx.beginPath(); ctx.moveTo(x(s), top); ctx.lineTo(x(s), h - bottom); ctx.stroke();
    }
    ctx.textAlign = 'right';
    ctx.fillText(formatAxis(hi), left - 4, top + 8);
    ctx.fillText(formatAxis(lo), left - 4, h - bottom);
    ctx.textAlign = 'left';
    ctx.fillText(`${tStart_s.toFixed(1)} s`, left, h - 2);
    ctx.textAlign = 'right';
    ctx.fillText(`${tEnd_s.toFixed(1)} s`, w - right, h - 2);
    ctx.setLineDash([4, 3]);
    for (const limit of limits) {
      ctx.strokeStyle = limit.colour;
      ctx.beginPath(); ctx.moveTo(left, y(limit.value)); ctx.lineTo(w - right, y(limit.value)); ctx.stroke();
    }
    ctx.setLineDash([]);
    ctx.lineWidth = 1.5;
    for (const s of series) {
      ctx.strokeStyle = s.colour;
      ctx.beginPath();
      let drawing = false;
      for (let k = 0; k < n; ++k) {
        const t = history.t(k);
        if (t < tStart_s) continue;
        const value = s.value(k);
        if (!Number.isFinite(value)) { drawing = false; continue; }
        const px = x(t), py = y(Math.min(hi, Math.max(lo, value)));
        if (drawing) ctx.lineTo(px, py); else ctx.moveTo(px, py);
        drawing = true;
      }
      ctx.stroke();
    }
  }

  function formatAxis(value) {
    return Math.abs(value) >= 100 ? value.toFixed(0) : value.toFixed(1);
  }

  // The range of the finite values of some series over the window.
  function seriesRange(series) {
    const n = history.size;
    const tStart_s = n > 0 ? history.t(n - 1) - CHART_WINDOW_S : 0;
    let lo = Infinity, hi = -Infinity;
    for (let k = 0; k < n; ++k) {
      if (history.t(k) < tStart_s) continue;
      for (const s of series) {
        const value = s.value(k);
        if (Number.isFinite(value)) { lo = Math.min(lo, value); hi = Math.max(hi, value); }
      }
    }
    return [lo, hi];
  }

  function drawCharts() {
    const device = (hello && hello.device) || {};
    const min_n = Number(device.tension_min_n) || 0, max_n = Number(device.tension_max_n) || 1;
    const tensionSeries = [];
    for (let w = 0; w < history.wires; ++w)
      tensionSeries.push({ colour: WIRE_CHART_COLOURS[w % WIRE_CHART_COLOURS.length], value: (k) => history.tension(k, w) });
    // Scaled to what the wires carry (tensions mostly sit far below tension_max_n); each limit
    // is drawn where it falls on the scale.
    const [, tensionHigh_n] = seriesRange(tensionSeries);
    const tensionTop_n = Math.min(max_n * 1.08, Math.max(4 * min_n, 1, Number.isFinite(tensionHigh_n) ? 1.2 * tensionHigh_n : 0));
    const tensionLimits = [{ value: min_n, colour: '#5fb3ff' }];
    if (max_n <= tensionTop_n) tensionLimits.push({ value: max_n, colour: '#f0685f' });
    drawChart(ui.chartTension, tensionSeries, 0, tensionTop_n, tensionLimits);
    const forceSeries = [{ colour: '#58c47c', value: (k) => history.force(k) }];
    const [, forceHigh_n] = seriesRange(forceSeries);
    drawChart(ui.chartForce, forceSeries, 0, Math.max(1, Number.isFinite(forceHigh_n) ? forceHigh_n * 1.1 : 1), []);
    const zSeries = [{ colour: '#e6b450', value: (k) => history.surfaceZ(k) }, { colour: '#f2f2f2', value: (k) => history.z(k) }];
    let [zLow_mm, zHigh_mm] = seriesRange(zSeries);
    if (!Number.isFinite(zLow_mm)) { zLow_mm = 0; zHigh_mm = 1; }
    const pad_mm = Math.max(1, 0.08 * (zHigh_mm - zLow_mm));
    drawChart(ui.chartZ, zSeries, zLow_mm - pad_mm, zHigh_mm + pad_mm, []);
  }

  // --- Text panels ----------------------------------------------------------------------------------
  // The metrics shown, in this order, when present: [key, label, format].
  const fixed = (digits, unit) => (value) => `${value.toFixed(digits)}${unit ? ` ${unit}` : ''}`;
  const METRICS_SHOWN = [
    ['stereo_fps', 'stereo', fixed(1, 'fps')],
    ['stereo_ms_mean', 'stereo time, mean', fixed(2, 'ms')],
    ['latency_ms_p95', 'latency, p95', fixed(2, 'ms')],
    ['latency_ms_last', 'latency, last', fixed(2, 'ms')],
    ['haptic_rate_hz', 'haptic rate', fixed(1, 'Hz')],
    ['haptic_period_p99_dev_ms', 'haptic period p99 deviation', fixed(3, 'ms')],
    ['haptic_overruns_over_1ms', 'haptic overruns > 1 ms', fixed(0)],
    ['contact_share', 'contact share', (value) => `${(100 * value).toFixed(1)} %`],
  ];

  // Fills a <dl> with [label, text] rows, reusing its elements while the labels are the same.
  function fillList(list, rows) {
    const labels = rows.map((r) => r[0]).join('\n');
    if (list.dataset.labels !== labels) {
      list.textContent = '';
      for (const [label] of rows) {
        const dt = document.createElement('dt'), dd = document.createElement('dd');
        dt.textContent = label;
        list.append(dt, dd);
      }
      list.dataset.labels = labels;
    }
    const values = list.querySelectorAll('dd');
    rows.forEach((r, k) => { if (values[k].textContent !== r[1]) values[k].textContent = r[1]; });
  }

  // A number without a format of its own: integers whole, others to 4 significant digits.
  const plainNumber = (value) => (Number.isInteger(value) ? String(value) : String(Number(value.toPrecision(4))));

  function formatValue(value, format) {
    if (typeof value === 'number') return Number.isFinite(value) ? (format || plainNumber)(value) : '–';
    if (typeof value === 'boolean') return value ? 'yes' : 'no';
    if (value === null || value === undefined) return '–';
    return typeof value === 'object' ? JSON.stringify(value) : String(value);
  }

  function showMetrics(metrics) {
    const rows = [];
    for (const [key, label, format] of METRICS_SHOWN) if (key in metrics) rows.push([label, formatValue(metrics[key], format)]);
    for (const key of Object.keys(metrics).sort()) {
      if (key.startsWith('viewer_')) rows.push([key.slice(7).replace(/_/g, ' '), formatValue(metrics[key])]);
    }
    if (rows.length === 0) rows.push(['–', 'no known metrics in the message']);
    fillList(ui.metrics, rows);
  }

  function whoHasTheFinger(sample) {
    const replay = hello && hello.mode === 'replay';
    if (replay && hello.steered_recorded === false) return 'not recorded (a trace without the steered column)';
    if (sample.steered) return replay ? 'a page steered it' : 'a page (steering)';
    if (hello && hello.simulated_user === false) return 'the person at the device';
    return 'the virtual user (its path)';
  }

  function showFingerText(sample) {
    const mm = (value) => (Number.isFinite(value) ? `${value.toFixed(1)} mm` : '–');
    const f = sample.force_n;
    const rows = [
      ['thimble x, y, z', sample.thimble_mm.map((value) => (Number.isFinite(value) ? value.toFixed(1) : '–')).join(', ') + ' mm'],
      ['surface z', mm(sample.surfaceZ_mm)],
      ['|force|', `${Math.hypot(f[0], f[1], f[2]).toFixed(2)} N`],
      ['tensions', sample.tensions_n.map((value) => value.toFixed(2)).join(', ') + ' N'],
      ['contact', sample.contact ? 'yes' : 'no'],
      ['safety hold', sample.safetyHold ? 'yes' : 'no'],
      ['who has the finger', whoHasTheFinger(sample)],
    ];
    fillList(ui.finger, rows);
  }

  // --- Drawing loop -------------------------------------------------------------------------------
  let lastRender_ms = -Infinity, lastCharts_ms = -Infinity, chartsDirty = false, countersDirty = false;

  // The frame counter (counted while paused too).
  function showCounters() {
    ui.framesReceived.textContent = String(hook.framesReceived);
    ui.framesMissed.textContent = framesMissed > 0 ? `(${framesMissed} not received)` : '';
    countersDirty = false;
  }
  function applyPending(now_ms) {
    const sample = dueSample(now_ms);
    if (sample) {
      latestSample = sample;
      hapticDirty = true;
    }
    if (frameDirty && latestFrame) {
      const reliefHeight_mm = Number(hello && hello.relief && hello.relief.height_mm) || 30;
      heldFrame = latestFrame;
      hook.grid = { frame: heldFrame.index, columns: heldFrame.columns, rows: heldFrame.rows, spacing_mm: heldFrame.spacing_mm };
      scene3d.showFrame(heldFrame, reliefHeight_mm, ui.texture.checked);
      if (!cameraPlaced) { scene3d.placeCamera(heldFrame, reliefHeight_mm); cameraPlaced = true; }
      drawImages(heldFrame);
      frameDirty = false;
    }
    if (hapticDirty && latestSample) {
      scene3d.showSample(latestSample);
      hook.thimble = latestSample.thimble_mm.slice();
      hook.thimbleT_s = latestSample.t_s;
      hook.steered = latestSample.steered;
      ui.steeredBadge.hidden = !latestSample.steered;
      hapticDirty = false;
      chartsDirty = true;
    }
  }

  function loop(now_ms) {
    requestAnimationFrame(loop);
    try {
      if (now_ms - lastRender_ms >= renderInterval_ms - 2) {  // 2 ms: the display refresh jitters
        if (!paused) applyPending(performance.now());
        if (countersDirty) showCounters();
        if (scene3d.render() && heldFrame) hook.ready = true;
        lastRender_ms = now_ms;
      }
      if (!paused && now_ms - lastCharts_ms >= chartInterval_ms - 2) {
        if (chartsDirty) {
          drawCharts();
          if (latestSample) showFingerText(latestSample);
          chartsDirty = false;
        }
        if (metricsDirty && latestMetrics) { showMetrics(latestMetrics); metricsDirty = false; }
        lastCharts_ms = now_ms;
      }
    } catch (error) {
      reportError(error);
    }
  }

  // --- Controls -------------------------------------------------------------------------------------
  ui.pause.addEventListener('click', () => {
    paused = !paused;
    hook.paused = paused;
    ui.pause.textContent = paused ? 'Resume' : 'Pause';
    if (!paused) chartsDirty = true;
  });

  ui.texture.addEventListener('change', () => scene3d.setTextured(ui.texture.checked));

  function setSteering(on) {
    steering = on && !runEnded;
    ui.take.disabled = steering || runEnded !== null;
    ui.release.disabled = !steering;
    ui.steerHint.hidden = !steering;
    ui.scene.classList.toggle('steering-on', steering);
    scene3d.setSteeringControls(steering);
    steerTarget = null;
    if (moveTimer !== null) { clearTimeout(moveTimer); moveTimer = null; }
  }

  ui.take.addEventListener('click', () => { if (send({ type: 'take' })) setSteering(true); });
  ui.release.addEventListener('click', () => { send({ type: 'release' }); setSteering(false); });

  // Sends the newest steering target now or, within MOVE_MIN_INTERVAL_MS of the last, then.
  function sendMove() {
    moveTimer = null;
    if (!steering || !steerTarget) return;
    if (send({ type: 'move', x_mm: steerTarget[0], y_mm: steerTarget[1] })) hook.steerTarget = steerTarget;
    lastMoveSent_ms = performance.now();
    steerTarget = null;
  }

  scene3d.canvas.addEventListener('pointermove', (event) => {
    if (!steering || event.shiftKey) return;
    const point = scene3d.pick(event.clientX, event.clientY);
    if (!point) return;
    const device = (hello && hello.device) || {};
    const lo = device.workspace_min_mm || [-Infinity, -Infinity], hi = device.workspace_max_mm || [Infinity, Infinity];
    const round = (value) => Math.round(value * 100) / 100;
    const x_mm = round(Math.min(hi[0], Math.max(lo[0], point.x))), y_mm = round(Math.min(hi[1], Math.max(lo[1], point.y)));
    steerTarget = [x_mm, y_mm];
    scene3d.showSteerTarget(x_mm, y_mm);
    const wait_ms = lastMoveSent_ms + MOVE_MIN_INTERVAL_MS - performance.now();
    if (wait_ms <= 0) sendMove();
    else if (moveTimer === null) moveTimer = setTimeout(sendMove, wait_ms);
  });

  ui.play.addEventListener('click', () => send({ type: replayPlaying ? 'pause' : 'play' }));

  function sendSeek() {
    seekTimer = null;
    send({ type: 'seek', t_s: Number(ui.timeline.value) });
    lastSeekSent_ms = performance.now();
  }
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

  connect();
  requestAnimationFrame(loop);
})();
