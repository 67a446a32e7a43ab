// Label-value lists (the <dl class="pairs"> of the finger and metrics panels) and how their values are written.

// Fills a <dl> with [label, text] rows, reusing its elements while the labels are the same.
export function fillList(list, rows) {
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

// A value of a JSON message as text; format: how to write a finite number (else plainNumber).
export function formatValue(value, format) {
  if (typeof value === 'number') return Number.isFinite(value) ? (format || plainNumber)(value) : '–';
  if (typeof value === 'boolean') return value ? 'yes' : 'no';
  if (value === null || value === undefined) return '–';
  return typeof value === 'object' ? JSON.stringify(value) : String(value);
}
