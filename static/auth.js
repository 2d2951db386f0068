// The admin token box shared by every dashboard page (docs/design.md: admin endpoints take
// `Authorization: Bearer <token>`). The token is typed once per browser tab and kept in
// sessionStorage only: never in the address, never in localStorage, gone when the tab
// closes. Importing this module makes every SPAT.api call of the page send it.
const KEY = 'spat.admin.token';

export function token() {
  try { return sessionStorage.getItem(KEY) || null; } catch (_) { return null; }
}

function setToken(t) {
  try {
    if (t) sessionStorage.setItem(KEY, t);
    else sessionStorage.removeItem(KEY);
  } catch (_) { /* storage disabled: the token lives only as long as the page */ }
  document.dispatchEvent(new CustomEvent('spat:token', { detail: { present: !!t } }));
}

SPAT.authorize(token);

// What the server refused, by path, so the box can say what the token does (not) grant.
const denied = new Map();
document.addEventListener('spat:denied', (e) => {
  denied.set(e.detail.path.split('?')[0], e.detail);
  refresh();
});

let box = null;

/** Draws the token box into `host` (an element or its id). `purpose` says what it unlocks. */
export function mountTokenBox(host, purpose) {
  const root = typeof host === 'string' ? document.getElementById(host) : host;
  if (!root) return null;
  root.classList.add('token-box');
  root.innerHTML = `<details>
      <summary>Admin token <span class="token-state"></span></summary>
      <form class="controls token-form" autocomplete="off">
        <label for="admin-token">Token</label>
        <input id="admin-token" type="password" autocomplete="off" spellcheck="false" size="24">
        <button type="submit">Use for this tab</button>
        <button type="button" class="token-forget">Forget</button>
      </form>
      <p class="muted token-purpose"></p>
      <p class="token-denied" role="status" aria-live="polite"></p>
    </details>`;
  root.querySelector('.token-purpose').textContent = `${purpose ? purpose + ' ' : ''}Kept in this tab only (sessionStorage), sent as Authorization: Bearer on this page's API calls.`;
  const form = root.querySelector('form');
  form.addEventListener('submit', (e) => {
    e.preventDefault();
    const input = form.querySelector('input');
    const t = input.value.trim();
    input.value = '';
    denied.clear();
    setToken(t || null);
  });
  root.querySelector('.token-forget').addEventListener('click', () => {
    denied.clear();
    setToken(null);
  });
  box = root;
  refresh();
  return root;
}

function refresh() {
  if (!box) return;
  const has = !!token();
  box.querySelector('.token-state').textContent = has ? '(set for this tab)' : '(none: public data only)';
  box.classList.toggle('has-token', has);
  const refused = [...denied.entries()];
  box.querySelector('.token-denied').textContent = refused.length
    ? `${has ? 'The token does not grant' : 'Needs a token'}: ${refused.map(([p]) => p).join(', ')}.`
    : '';
  if (refused.length) box.querySelector('details').open = true;
}

document.addEventListener('spat:token', refresh);
