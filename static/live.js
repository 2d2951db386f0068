// Pushed changes for the dashboards (docs/design.md, "Pushed changes"): follows a
// Server-Sent Events stream of the API with fetch streaming, so the request carries the
// tab's token in the Authorization header like every other call (EventSource cannot send
// headers, and a token never goes in a URL). Resumes with Last-Event-ID after a dropped
// connection, so no change is missed; backs off while the server is away.
import { token } from '/static/auth.js';

/** Parses one SSE block ("event: …\nid: …\ndata: …") into {event, id, data}. */
export function parseBlock(block) {
  let event = 'message', id = null;
  const data = [];
  for (const line of block.split('\n')) {
    if (!line || line.startsWith(':')) continue;
    const k = line.indexOf(':');
    const field = k < 0 ? line : line.slice(0, k);
    let value = k < 0 ? '' : line.slice(k + 1);
    if (value.startsWith(' ')) value = value.slice(1);
    if (field === 'event') event = value;
    else if (field === 'data') data.push(value);
    else if (field === 'id') id = value;
  }
  if (!data.length) return { event, id, data: null };
  const text = data.join('\n');
  try { return { event, id, data: JSON.parse(text) }; } catch (_) { return { event, id, data: text }; }
}

/**
 * Follows the stream at `path`, calling `onEvent(event, data, id)` for each event and
 * `onState(state, detail)` with 'connecting' | 'live' | 'reconnecting' | 'refused'.
 * Returns {stop()}.
 */
export function follow(path, onEvent, onState = () => {}) {
  let lastId = null, stopped = false, ctrl = null, backoff = 500;
  const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
  async function run() {
    while (!stopped) {
      ctrl = new AbortController();
      const headers = { Accept: 'text/event-stream' };
      const t = token();
      if (t) headers.Authorization = 'Bearer ' + t;
      if (lastId !== null) headers['Last-Event-ID'] = lastId;
      onState(lastId === null ? 'connecting' : 'reconnecting');
      try {
        const res = await fetch(path, { headers, cache: 'no-store', signal: ctrl.signal });
        if (res.status >= 400 && res.status < 500) {
          onState('refused', res.status);
          return; // another token is needed: the page reloads when one is entered
        }
        if (!res.ok || !res.body) throw new Error('HTTP ' + res.status);
        onState('live');
        backoff = 500;
        const reader = res.body.pipeThrough(new TextDecoderStream()).getReader();
        let buf = '';
        for (;;) {
          const { value, done } = await reader.read();
          if (done) break;
          buf = (buf + value).replace(/\r\n?/g, '\n');
          let i;
          while ((i = buf.indexOf('\n\n')) >= 0) {
            const ev = parseBlock(buf.slice(0, i));
            buf = buf.slice(i + 2);
            if (ev.id !== null) lastId = ev.id;
            if (ev.data !== null) onEvent(ev.event, ev.data, ev.id);
          }
        }
      } catch (_) {
        if (stopped) return;
      }
      if (stopped) return;
      onState('reconnecting');
      await sleep(backoff);
      backoff = Math.min(backoff * 2, 15000);
    }
  }
  run();
  return { stop() { stopped = true; if (ctrl) ctrl.abort(); } };
}

/** `fn` at most once per `ms`, after the last call (bursts of events make one redraw). */
export function debounce(fn, ms) {
  let timer = null;
  return (...args) => {
    clearTimeout(timer);
    timer = setTimeout(() => fn(...args), ms);
  };
}

/** A small "live" badge in `host`, driven by follow()'s onState. */
export function liveBadge(host) {
  const b = document.createElement('span');
  b.className = 'badge none live-state';
  b.setAttribute('role', 'status');
  b.textContent = 'connecting…';
  host.appendChild(b);
  return (state, detail) => {
    b.dataset.state = state;
    b.className = 'badge live-state ' + (state === 'live' ? 'good' : 'none');
    b.textContent = {
      connecting: 'connecting…',
      live: 'live: updates without reload',
      reconnecting: 'reconnecting…',
      refused: `not live (the server refused the stream: ${detail})`,
    }[state] || state;
  };
}
