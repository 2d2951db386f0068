// /dashboard: tasks with their counts and template state; environments with snapshot counts.
import { mountTokenBox } from '/static/auth.js';
import { follow } from '/static/live.js';

mountTokenBox('token-box', 'An admin token shows what only an admin may read.');
document.addEventListener('spat:token', () => location.reload());

(async () => {
  const { apiAll, apiOptional, has, escapeHtml: h, colour } = SPAT;
  const $ = (id) => document.getElementById(id);
  try {
    const [tasks, envs] = await Promise.all([apiAll('/api/v1/tasks'), apiAll('/api/v1/environments')]);
    const withTemplate = await has('/api/v1/tasks/{id}/template');
    const templates = await Promise.all(tasks.map((t) => (withTemplate ? apiOptional(`/api/v1/tasks/${t.id}/template`).catch(() => null) : null)));
    // Training state: the newest retrain job of each task.
    const withJobs = await has('/api/v1/tasks/{id}/jobs');
    const jobs = await Promise.all(tasks.map((t) => (withJobs ? SPAT.api(`/api/v1/tasks/${t.id}/jobs?limit=1`).then((r) => (r.data.items || [])[0] || null).catch(() => null) : null)));
    templates.forEach((tpl, i) => { if (tpl && jobs[i]) tpl.job = jobs[i]; else if (!tpl && jobs[i]) templates[i] = { untrained: true, job: jobs[i] }; });

    // Tasks table.
    if (!tasks.length) {
      $('tasks').innerHTML = '<p class="notice">No tasks yet.</p>';
    } else {
      const rows = tasks.map((t, i) => {
        const tpl = templates[i];
        const state = templateState(tpl, withTemplate);
        return `<tr>
          <td><a href="/dashboard/task?id=${t.id}">${h(t.name)}</a></td>
          <td>${t.items.map((it) => `${h(it.item)}${it.count > 1 ? ' ×' + it.count : ''}`).join(', ')}</td>
          <td class="num">${t.sessions}</td><td class="num">${t.completed_sessions}</td><td class="num">${t.placements}</td>
          <td id="task-${t.id}-template">${state}</td>
          <td><a href="/crowd?task=${t.id}">Demonstrate<span class="visually-hidden"> ${h(t.name)}</span></a></td></tr>`;
      });
      $('tasks').innerHTML = '';
      $('tasks').appendChild(SPAT.scrollBox(`<table class="data" id="tasks-table"><caption class="visually-hidden">Tasks</caption>
        <thead><tr><th scope="col">Task</th><th scope="col">Items</th><th scope="col" class="num">Sessions</th><th scope="col" class="num">Completed</th><th scope="col" class="num">Placements</th><th scope="col">Template</th><th scope="col">Crowd</th></tr></thead>
        <tbody>${rows.join('')}</tbody></table>`, 'Tasks table'));
      $('tasks-chart').appendChild(Charts.figure(Charts.bars(tasks.map((t, i) => ({ label: t.name, value: t.placements, colour: colour(i) })), {
        id: 'placements-per-task', label: 'Placements per task', yLabel: 'placements (count)', xLabel: 'task',
      }), 'Crowd placements stored per task (all sessions, demo and crowd).'));
    }

    // Environments table.
    if (!envs.length) {
      $('envs').innerHTML = '<p class="notice">No environments yet. A robot creates one with POST /api/v1/environments.</p>';
    } else {
      const rows = envs.map((e) => {
        const env = e.environment || e;
        return `<tr><td><a href="/dashboard/environment?id=${env.id}">${h(env.name)}</a></td>
          <td class="num">${env.surfaces.length}</td><td class="num">${env.items.length}</td><td class="num" id="env-${env.id}-snapshots">${e.snapshots}</td></tr>`;
      });
      $('envs').innerHTML = '';
      $('envs').appendChild(SPAT.scrollBox(`<table class="data" id="envs-table"><caption class="visually-hidden">Environments</caption>
        <thead><tr><th scope="col">Environment</th><th scope="col" class="num">Surfaces</th><th scope="col" class="num">Items</th><th scope="col" class="num">Snapshots</th></tr></thead>
        <tbody>${rows.join('')}</tbody></table>`, 'Environments table'));
      $('envs-chart').appendChild(Charts.figure(Charts.bars(envs.map((e, i) => ({ label: (e.environment || e).name, value: e.snapshots, colour: colour(i + 4) })), {
        id: 'snapshots-per-environment', label: 'Snapshots per environment', yLabel: 'snapshots (count)', xLabel: 'environment', width: 420,
      }), 'Observation snapshots stored per environment.'));
    }

    // Live: each task's new template versions and each environment's snapshots arrive on
    // their streams and update the tables in place. A browser keeps about six connections
    // per server for all its tabs, so at most LIVE streams are held open (environments
    // first: robots change them most often); the rest say so.
    const LIVE = 3;
    let open = 0;
    for (const e of envs) {
      const env = e.environment || e;
      if (open >= LIVE) break;
      open += 1;
      let count = Number(e.snapshots) || 0;
      const seen = new Set();
      follow(`/api/v1/environments/${env.id}/events`, (event, data) => {
        if (event !== 'snapshot' || seen.has(data.id)) return;
        seen.add(data.id);
        count += 1;
        const cell = $(`env-${env.id}-snapshots`);
        if (cell) cell.textContent = String(count);
      });
    }
    if (withTemplate) {
      tasks.forEach((t, i) => {
        if (open >= LIVE) return;
        open += 1;
        let latest = templates[i] && templates[i].version !== undefined ? Number(templates[i].version) : 0;
        follow(`/api/v1/tasks/${t.id}/template/events`, async (event, data) => {
          if (event !== 'version' || Number(data.version) <= latest) return;
          latest = Number(data.version);
          const tpl = await apiOptional(`/api/v1/tasks/${t.id}/template`).catch(() => null);
          const cell = $(`task-${t.id}-template`);
          if (tpl && cell) cell.innerHTML = templateState(tpl, true);
        });
      });
    }
    const total = tasks.length * (withTemplate ? 1 : 0) + envs.length;
    $('live').textContent = total > open
      ? `Live: ${open} of ${total} rows update without reload (environments first); reload for the others.`
      : 'Live: every row updates without reload.';
  } catch (e) {
    const f = $('fatal');
    f.textContent = e.status === 401 || e.status === 403
      ? `This needs a token the server accepts (${e.message}): enter it in “Admin token” above.`
      : 'Cannot load the dashboard: ' + e.message;
    f.hidden = false;
  }

  function templateState(tpl, available) {
    if (!available) return '<span class="badge none">not available on this server</span>';
    if (!tpl) return '<span class="badge none">not trained yet</span>';
    if (tpl.untrained) return `<span class="badge none">not trained yet · job ${h(tpl.job.state)}</span>`;
    const inner = tpl.template && typeof tpl.template === 'object' && !Array.isArray(tpl.template) ? tpl.template : tpl;
    const models = inner.models || [];
    const valid = models.filter((m) => m.valid).length;
    const bits = [];
    if (tpl.version !== undefined) bits.push('v' + h(tpl.version));
    bits.push(`${models.length} models, ${valid} valid`);
    if (tpl.placements !== undefined) bits.push(`${h(tpl.placements)} placements`);
    const status = tpl.status || tpl.state || (tpl.job && (tpl.job.state || tpl.job.status));
    if (status) bits.push(`${tpl.job ? 'job ' : ''}${h(status)}`);
    return `<span class="badge good">${bits.join(' · ')}</span>`;
  }
})();
