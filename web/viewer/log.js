// The footer's log line and the header's connection status.
import { hook } from './hook.js';
import { ui } from './dom.js';

export function showLog(text, isError) {
  const time = new Date().toLocaleTimeString();
  ui.log.textContent = `${time} ${text}`;
  ui.log.className = isError ? 'log log-error' : 'log';
}

// What went wrong on this page: on the log line and in the test hook's errors.
export function reportError(error) {
  const text = String(error && error.message ? error.message : error);
  hook.errors.push(text);
  showLog(`error: ${text}`, true);
}

export function setConnection(state, text) {
  ui.connection.textContent = text;
  ui.connection.className = `status status-${state}`;
}
