// What the live viewer costs (docs/viewer.md, "Cost"): `videt run` on the synthetic scene for
// SECONDS without the viewer, with it and no page, then with CLIENTS pages (raw WebSocket readers on loopback that read and
// count every message, as light as a client can be, so that the numbers are the server's), and
// the metrics side by side: bytes per second per client, the encoder's time and CPU time per
// frame, capture → relief latency, the haptic loop's period deviation and overruns.
// Usage: node bench/viewer_cost.mjs BUILD/videt [SECONDS=20] [CLIENTS=3]   (prints JSON)
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import net from 'node:net';
import crypto from 'node:crypto';

const [videt, seconds = '20', clients = '3'] = process.argv.slice(2);
if (!videt) {
  console.error('usage: node bench/viewer_cost.mjs BUILD/videt [SECONDS] [CLIENTS]');
  process.exit(2);
}

// A client's pong (masked, as a client's frames must be) to the server's ping with that payload:
// the server closes a page that answers none of its pings for 20 s (docs/viewer.md, Security).
function pong(payload) {
  const mask = crypto.randomBytes(4);
  const frame = Buffer.alloc(6 + payload.length);
  frame[0] = 0x8a;
  frame[1] = 0x80 | payload.length;  // a ping's payload is at most 125 bytes
  mask.copy(frame, 2);
  for (let i = 0; i < payload.length; i++) frame[6 + i] = payload[i] ^ mask[i % 4];
  return frame;
}

// A page that reads everything: the handshake, then WebSocket frames counted by kind (and
// answers pings).
function reader(port, token) {
  const counts = { bytes: 0, frames: 0, haptic: 0, metrics: 0 };
  const socket = net.connect(port, '127.0.0.1');
  let pending = Buffer.alloc(0), upgraded = false;
  socket.on('connect', () => socket.write(
    `GET /ws?token=${token} HTTP/1.1\r\nHost: 127.0.0.1:${port}\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n` +
    `Sec-WebSocket-Key: ${crypto.randomBytes(16).toString('base64')}\r\nSec-WebSocket-Version: 13\r\n\r\n`));
  socket.on('data', (chunk) => {
    counts.bytes += chunk.length;
    pending = Buffer.concat([pending, chunk]);
    if (!upgraded) {
      const end = pending.indexOf('\r\n\r\n');
      if (end < 0) return;
      upgraded = true;
      pending = pending.subarray(end + 4);
    }
    for (;;) {
      if (pending.length < 2) return;
      let length = pending[1] & 0x7f, head = 2;
      if (length === 126) { if (pending.length < 4) return; length = pending.readUInt16BE(2); head = 4; }
      else if (length === 127) { if (pending.length < 10) return; length = Number(pending.readBigUInt64BE(2)); head = 10; }
      if (pending.length < head + length) return;
      const opcode = pending[0] & 0x0f;
      if (opcode === 9) socket.write(pong(pending.subarray(head, head + length)));  // as a browser does
      const kind = opcode === 2 ? pending[head + 4] : 0;
      if (kind === 2) counts.frames++; else if (kind === 3) counts.haptic++; else if (kind === 4) counts.metrics++;
      pending = pending.subarray(head + length);
    }
  });
  socket.on('error', () => {});
  return { counts, socket };
}

// pages < 0: without --serve.
function run(pages) {
  return new Promise((resolve, reject) => {
    const args = ['run', '--source', 'synthetic:person', '--seconds', seconds, '--json'];
    if (pages >= 0) args.push('--serve', '127.0.0.1:0');
    const child = spawn(videt, args, { stdio: ['ignore', 'pipe', 'pipe'] });
    let out = '', err = '';
    const readers = [];
    // The process's CPU time (user + system, all threads), read from /proc while it runs.
    let cpu_s = 0;
    const ticks_per_s = 100;  // USER_HZ on Linux
    const sample = setInterval(() => {
      try {
        const fields = fs.readFileSync(`/proc/${child.pid}/stat`, 'utf8').split(') ')[1].split(' ');
        cpu_s = (Number(fields[11]) + Number(fields[12])) / ticks_per_s;
      } catch { /* it has ended */ }
    }, 200);
    child.stdout.on('data', (d) => { out += d; });
    child.stderr.on('data', (d) => {
      err += d;
      const m = /viewer at http:\/\/127\.0\.0\.1:(\d+)\/\?token=([0-9a-f]{32})/.exec(err);
      if (m && readers.length === 0) for (let i = 0; i < pages; i++) readers.push(reader(Number(m[1]), m[2]));
    });
    child.on('exit', (code) => {
      clearInterval(sample);
      readers.forEach((r) => r.socket.destroy());
      if (code !== 0) return reject(new Error(`videt run exited ${code}: ${err}`));
      const m = JSON.parse(out);
      resolve({
        viewer: pages >= 0,
        clients: Math.max(pages, 0),
        bytes_per_s_per_client: pages > 0 ? readers.reduce((s, r) => s + r.counts.bytes, 0) / pages / m.seconds : 0,
        frames_per_s_per_client: pages > 0 ? readers.reduce((s, r) => s + r.counts.frames, 0) / pages / m.seconds : 0,
        viewer_encode_ms_mean: m.viewer_encode_ms_mean,
        viewer_encode_cpu_ms_mean: m.viewer_encode_cpu_ms_mean,
        viewer_frames_sent: m.viewer_frames_sent,
        viewer_frames_dropped: m.viewer_frames_dropped,
        viewer_bytes_sent: m.viewer_bytes_sent,
        process_cpu_s: cpu_s,
        process_cpu_ms_per_frame: m.frames ? (1e3 * cpu_s) / m.frames : 0,
        frames: m.frames,
        stereo_fps: m.stereo_fps,
        latency_ms_p50: m.latency_ms_p50,
        latency_ms_p95: m.latency_ms_p95,
        haptic_period_p99_dev_ms: m.haptic_period_p99_dev_ms,
        haptic_period_max_dev_ms: m.haptic_period_max_dev_ms,
        haptic_overruns_over_1ms: m.haptic_overruns_over_1ms,
      });
    });
  });
}

const rows = [];
for (const pages of [-1, 0, Number(clients)]) rows.push(await run(pages));
console.log(JSON.stringify({ seconds: Number(seconds), runs: rows }, null, 2));
