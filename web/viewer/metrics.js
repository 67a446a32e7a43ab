// The metrics panel: the run's metrics message (docs/viewer.md), the main ones by name, then the viewer's own.
import { ui } from './dom.js';
import { fillList, formatValue } from './pairs.js';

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

export function showMetrics(metrics) {
  const rows = [];
  for (const [key, label, format] of METRICS_SHOWN) if (key in metrics) rows.push([label, formatValue(metrics[key], format)]);
  for (const key of Object.keys(metrics).sort()) {
    if (key.startsWith('viewer_')) rows.push([key.slice(7).replace(/_/g, ' '), formatValue(metrics[key])]);
  }
  if (rows.length === 0) rows.push(['–', 'no known metrics in the message']);
  fillList(ui.metrics, rows);
}
