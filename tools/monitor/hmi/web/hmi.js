// The operator's page of neurodmc-monitor --http. The data come from the monitor's own joins
// (GET /api/events, server-sent) and, scrolling back, from its SQLite log (GET
// /api/history). The numbers drawn are the JSON's doubles, unrounded; only the table of the
// latest sample rounds them for reading. Hmi.drawn keeps what each chart was given, with
// the sequence number of every row, so that a test can compare it with the log.
'use strict';

const Hmi = (() => {
  const LIVE_SAMPLES = 1500;    // samples kept and drawn while live
  const HISTORY_SAMPLES = 1500; // samples per page of history
  const ACK_TIMEOUT_MS = 15000; // how long an action waits for the status to show it
  const COLORS = ['#1b6ca8', '#d1495b', '#2e933c', '#edae49', '#6a4c93', '#00798c'];
  const DASHED = [7, 4];
  const state = {
    loop: null, meta: null, status: null, live: new Map(), cycles: new Map(),
    cursor: {samples: 0, cycles: 0}, view: 'live', history: [], pending: [],
    charts: {}, drawn: {}, redrawQueued: false, source: null,
  };

  const $ = (id) => document.getElementById(id);
  const fmt = (v) => (v === null || v === undefined) ? '–' : Number(v).toPrecision(6);
  const at = (v, i) => (v === null || v === undefined) ? null : v[i];
  const named = (names, i, prefix) => (names && names[i]) || `${prefix}${i + 1}`;
  const unitOf = (units, i) => (units && units[i]) ? ` [${units[i]}]` : '';

  function token() {
    const field = $('token');
    return field ? field.value.trim() : '';
  }

  function rememberToken() {
    const fromHash = new URLSearchParams(location.hash.slice(1)).get('token');
    if (fromHash) sessionStorage.setItem('neurodmc-token', fromHash);
    const field = $('token');
    if (field) {
      field.value = sessionStorage.getItem('neurodmc-token') || '';
      field.addEventListener('change', () => sessionStorage.setItem('neurodmc-token', field.value.trim()));
    }
  }

  async function getJson(url) {
    const res = await fetch(url, {cache: 'no-store'});
    const body = await res.json();
    if (!res.ok) throw new Error(body.error || res.statusText);
    return body;
  }

  // ---- the loop list -------------------------------------------------------------------
  async function loopList() {
    rememberToken();
    const draw = async () => {
      try {
        const body = await getJson('/api/loops');
        $('connection').textContent = `domain ${body.domain}` + (body.read_only ? ' (read-only)' : '');
        $('connection').className = 'badge good';
        const rows = body.loops.map((s) => {
          const link = `/loop?id=${encodeURIComponent(s.loop_id)}${location.hash}`;
          return `<tr data-loop="${s.loop_id}"><td><a href="${link}">${s.loop_id}</a></td>` +
            `<td>${s.samples}</td><td>${s.rejected}</td><td>${s.late}</td>` +
            `<td>${s.have_status ? (s.auto_mode ? 'AUTO' : 'MANUAL') : '?'}</td>` +
            `<td>${s.have_status ? (s.learning ? 'on' : 'off') : '?'}</td>` +
            `<td>${s.cycles}</td><td>${s.controllers}</td></tr>`;
        });
        document.querySelector('#loops tbody').innerHTML = rows.join('');
      } catch (e) {
        $('connection').textContent = `no monitor: ${e.message}`;
        $('connection').className = 'badge bad';
      }
    };
    await draw();
    setInterval(draw, 1000);
  }

  // ---- the loop page -------------------------------------------------------------------
  // [low, high] of signal i from the meta's limits (null where none).
  function limitsOf(low, high, i) {
    const lim = state.meta.limits || {};
    return [at(lim[low], i), at(lim[high], i)];
  }

  function chartSpecs() {
    const m = state.meta, u = m.units, t = `time [${m.time_unit}]`;
    const specs = [];
    m.outputs.forEach((name, i) => specs.push({
      key: `cv${i}`, title: `CV ${name}: measured and set point`, xlabel: t,
      ylabel: name + unitOf(u.outputs, i), labels: ['t', name, `${name} set point`],
      series: {[`${name} set point`]: {strokePattern: DASHED, color: '#222'}},
      limits: limitsOf('y_min', 'y_max', i),
      row: (s) => [at(s.y, i), at(s.r, i)]}));
    m.disturbances.forEach((name, i) => specs.push({
      key: `d${i}`, title: `disturbance ${name}`, xlabel: t,
      ylabel: name + unitOf(u.disturbances, i), labels: ['t', name],
      row: (s) => [at(s.d, i)]}));
    m.inputs.forEach((name, i) => specs.push({
      key: `mv${i}`, title: `MV ${name}: U`, xlabel: t,
      ylabel: name + unitOf(u.inputs, i), labels: ['t', `U ${name}`],
      limits: limitsOf('u_min', 'u_max', i),
      row: (s) => [at(s.u, i)]}));
    m.inputs.forEach((name, i) => specs.push({
      key: `parts${i}`, title: `MV ${name}: U_c (DMC) and U_n (network), deviations`,
      xlabel: t, ylabel: `Δ${name}` + unitOf(u.inputs, i), labels: ['t', 'U_c', 'U_n'],
      row: (s) => [at(s.u_dmc, i), at(s.u_network, i)]}));
    specs.push({
      key: 'dud', title: 'ΔU_d: the DMC move that answers the disturbance (the learning signal)',
      xlabel: t, ylabel: 'ΔU_d', labels: ['t', ...m.inputs.map((n) => `ΔU_d ${n}`)],
      row: (s) => m.inputs.map((n, i) => at(s.dud, i))});
    return specs;
  }

  // A chart's box: its title, its legend (beside the title, never over the data), its plot.
  function makeChart(key, title) {
    const box = document.createElement('div');
    box.className = 'chart';
    box.innerHTML = `<h3>${title}</h3><div class="legend" id="legend-${key}"></div><div class="plot" id="chart-${key}"></div>`;
    $('charts').appendChild(box);
    return {plot: box.querySelector('.plot'), legend: box.querySelector('.legend')};
  }

  // Numbers as people read them: 4 significant digits on the axes (0.0354, 96.25, 619.1),
  // 6 in the legend; never a fixed count of decimals (2 made 0.035 and 0.044 both "0.04").
  const short = (digits) => (v) => String(Number(Number(v).toPrecision(digits)));

  function chartOptions(box, labels, extra) {
    return Object.assign({
      labels, legend: 'always', labelsDiv: box.legend, labelsSeparateLines: false,
      colors: COLORS.slice(0, labels.length - 1), axisLabelWidth: 60,
      axes: {y: {axisLabelFormatter: short(4), valueFormatter: short(6)}}}, extra);
  }

  // The y range of @p rows and @p limits with 5 % to spare, so that a limit at the edge of
  // the data (F_a at its minimum of 0) is not hidden under the axis; null: dygraphs' own.
  function rangeWith(rows, limits) {
    const levels = limits.filter((x) => x !== null && Number.isFinite(x));
    if (!levels.length) return null;
    const values = levels.slice();
    for (const row of rows) for (const v of row.slice(1)) if (v !== null) values.push(v);
    const lo = Math.min(...values), hi = Math.max(...values), pad = 0.05 * (hi - lo || 1);
    return [lo - pad, hi + pad];
  }

  // The limits as red dashed lines under the data (drawn, not data: the rows stay the log's).
  function drawLimits(limits) {
    return (ctx, area, g) => {
      ctx.save();
      ctx.strokeStyle = '#c62828';
      ctx.setLineDash(DASHED);
      for (const v of limits.filter((x) => x !== null && Number.isFinite(x))) {
        const y = g.toDomYCoord(v);
        ctx.beginPath(); ctx.moveTo(area.x, y); ctx.lineTo(area.x + area.w, y); ctx.stroke();
      }
      ctx.restore();
    };
  }

  function shownSamples() {
    if (state.view !== 'live') return state.history;
    return Array.from(state.live.values()).sort((a, b) => a.seq - b.seq);
  }

  function draw() {
    state.redrawQueued = false;
    const samples = shownSamples().filter((s) => s.t !== null);
    for (const spec of state.specs) {
      const rows = samples.map((s) => [s.t, ...spec.row(s)]);
      state.drawn[spec.key] = {labels: spec.labels, seq: samples.map((s) => s.seq), rows, limits: spec.limits || []};
      const data = rows.length ? rows : [[0, ...spec.labels.slice(1).map(() => null)]];
      if (!state.charts[spec.key]) {
        if (typeof Dygraph === 'undefined') continue;  // no libjs-dygraphs on the monitor
        const limits = spec.limits || [];
        const box = makeChart(spec.key, limits.some((x) => x !== null) ? `${spec.title} (limits dashed red)` : spec.title);
        state.charts[spec.key] = new Dygraph(box.plot, data, chartOptions(box, spec.labels, {
          xlabel: spec.xlabel, ylabel: spec.ylabel, series: spec.series || {},
          underlayCallback: drawLimits(limits), valueRange: rangeWith(rows, limits)}));
      } else {
        state.charts[spec.key].updateOptions({file: data, valueRange: rangeWith(rows, spec.limits || [])});
      }
    }
    drawIse();
    drawLatest();
    $('window').textContent = state.view === 'live'
      ? `live: the last ${samples.length} samples`
      : `history from the log: samples ${samples.length ? samples[0].seq : '–'}–${samples.length ? samples[samples.length - 1].seq : '–'}`;
  }

  function drawIse() {
    const m = state.meta;
    const reference = new Map((m.dmc_alone || []).map((c) => [c.cycle, c.ise]));
    const cycles = Array.from(state.cycles.values()).sort((a, b) => a.cycle - b.cycle);
    const numbers = new Set([...cycles.map((c) => c.cycle), ...reference.keys()]);
    const rows = Array.from(numbers).sort((a, b) => a - b).map((n) => {
      const c = state.cycles.get(n), r = reference.get(n);
      const row = [n];
      m.outputs.forEach((name, i) => row.push(c ? at(c.ise, i) : null));
      if (reference.size) m.outputs.forEach((name, i) => row.push(r ? at(r, i) : null));
      return row;
    });
    const labels = ['cycle', ...m.outputs.map((n) => `ISE ${n}`)];
    if (reference.size) labels.push(...m.outputs.map((n) => `ISE ${n}, DMC alone`));
    state.drawn.ise = {labels, rows};
    if (typeof Dygraph === 'undefined') return;
    const data = rows.length ? rows : [[1, ...labels.slice(1).map(() => null)]];
    // Each CV's colour for both lines, the DMC-alone one dashed; a log axis, since learning
    // takes the ISE down by a factor of several.
    const colors = labels.slice(1).map((l, j) => COLORS[j % m.outputs.length]);
    const series = {};
    m.outputs.forEach((n) => { series[`ISE ${n}, DMC alone`] = {strokePattern: DASHED, drawPoints: false}; });
    const options = {file: data, labels, colors, series};
    if (!state.charts.ise) {
      const box = makeChart('ise', 'ISE per cycle' + (reference.size ? ', and DMC alone (dashed)' : ''));
      state.charts.ise = new Dygraph(box.plot, data, chartOptions(box, labels, Object.assign(options, {
        xlabel: 'cycle', ylabel: `ISE (log scale)`, logscale: true, drawPoints: true, pointSize: 3})));
    } else if (state.charts.ise.getLabels().length !== labels.length) {
      state.charts.ise.updateOptions(options);
    } else {
      state.charts.ise.updateOptions({file: data});
    }
  }

  function drawLatest() {
    const m = state.meta, u = m.units;
    const live = Array.from(state.live.values());
    const s = live.reduce((a, b) => (a === null || b.seq > a.seq ? b : a), null);
    if (!s) return;
    $('latest-seq').textContent = `(sample ${s.seq}, t = ${fmt(s.t)} ${m.time_unit})`;
    $('latest-seq').dataset.seq = s.seq;
    const rows = [];
    const add = (signal, label, value, unit) => rows.push(
      `<tr data-signal="${signal}"><th>${label}</th><td class="value" data-value="${value === null ? '' : value}">${fmt(value)}</td><td class="unit">${unit}</td></tr>`);
    m.outputs.forEach((n, i) => { add(`y:${n}`, n, at(s.y, i), (u.outputs || [])[i] || ''); add(`r:${n}`, `${n} set point`, at(s.r, i), (u.outputs || [])[i] || ''); });
    m.disturbances.forEach((n, i) => add(`d:${n}`, n, at(s.d, i), (u.disturbances || [])[i] || ''));
    m.inputs.forEach((n, i) => {
      add(`u:${n}`, `U ${n}`, at(s.u, i), (u.inputs || [])[i] || '');
      add(`u_dmc:${n}`, `U_c ${n}`, at(s.u_dmc, i), (u.inputs || [])[i] || '');
      add(`u_network:${n}`, `U_n ${n}`, at(s.u_network, i), (u.inputs || [])[i] || '');
      add(`dud:${n}`, `ΔU_d ${n}`, at(s.dud, i), (u.inputs || [])[i] || '');
    });
    document.querySelector('#latest tbody').innerHTML = rows.join('');
  }

  function drawStatus(s) {
    state.status = s;
    const counters = ['samples', 'joined', 'in_ise', 'rejected', 'late', 'held', 'overridden',
      'not_accepted', 'guarded', 'rollbacks', 'cycles', 'controllers', 'last_seq'];
    document.querySelector('#counters tbody').innerHTML = counters.map((c) =>
      `<tr><th>${c.replace('_', ' ')}</th><td class="value" data-counter="${c}">${s[c] === null ? '–' : s[c]}</td></tr>`).join('');
    const mode = $('mode'), learning = $('learning'), warnings = $('warnings');
    if (!s.have_status) {
      mode.textContent = 'no controller status yet'; mode.className = 'badge warn';
      learning.textContent = ''; return;
    }
    mode.textContent = s.auto_mode ? 'AUTO' : 'MANUAL';
    mode.className = 'badge ' + (s.auto_mode ? 'good' : 'warn');
    mode.dataset.mode = s.auto_mode ? 'auto' : 'manual';
    learning.textContent = s.learning_paused ? 'learning PAUSED' : (s.learning ? 'learning ON' : 'learning OFF');
    learning.className = 'badge ' + (s.learning ? 'good' : 'warn');
    learning.dataset.learning = s.learning ? 'on' : 'off';
    warnings.textContent = s.learning_warnings ? `learning warnings: ${s.learning_warnings}` : '';
    warnings.className = 'badge quiet' + (s.learning_warnings ? ' warn' : '');
    const fields = document.querySelectorAll('#setpoints input');
    fields.forEach((f, i) => { if (!f.dataset.touched && s.setpoint) f.value = at(s.setpoint, i); });
    settlePending(s);
  }

  function queueDraw() {
    if (state.redrawQueued) return;
    state.redrawQueued = true;
    setTimeout(draw, 250);
  }

  function connect() {
    const tail = state.cursor.samples === 0 ? `&tail=${LIVE_SAMPLES}` : '';
    const url = `/api/events?loop=${encodeURIComponent(state.loop)}&samples=${state.cursor.samples}&cycles=${state.cursor.cycles}${tail}`;
    const source = new EventSource(url);
    state.source = source;
    source.addEventListener('feed', (e) => {
      const batch = JSON.parse(e.data);
      $('connection').textContent = 'live'; $('connection').className = 'badge good';
      for (const s of batch.samples) state.live.set(s.seq, s);
      if (state.live.size > LIVE_SAMPLES) {
        const keys = Array.from(state.live.keys()).sort((a, b) => a - b);
        for (const k of keys.slice(0, keys.length - LIVE_SAMPLES)) state.live.delete(k);
      }
      for (const c of batch.cycles) state.cycles.set(c.cycle, c);
      state.cursor = batch.next;
      if (batch.status) drawStatus(batch.status);
      if (batch.samples.length || batch.cycles.length) queueDraw();
    });
    source.onerror = () => {
      $('connection').textContent = 'disconnected: retrying'; $('connection').className = 'badge bad';
      source.close();
      setTimeout(connect, 1000);
    };
  }

  // ---- history -------------------------------------------------------------------------
  async function showHistory(first) {
    const from = Math.max(0, first), to = from + HISTORY_SAMPLES - 1;
    const body = await getJson(`/api/history?loop=${encodeURIComponent(state.loop)}&from=${from}&to=${to}`);
    for (const c of body.cycles) state.cycles.set(c.cycle, c);
    state.history = body.samples;
    state.view = 'history';
    draw();
  }

  function firstShown() {
    const shown = shownSamples();
    return shown.length ? shown[0].seq : 0;
  }

  // ---- operator actions ----------------------------------------------------------------
  function logAction(text) {
    const li = document.createElement('li');
    li.dataset.state = 'sent';
    const time = new Date().toLocaleTimeString();
    li.textContent = `${time} ${text}: sent`;
    $('actions').prepend(li);
    return {li, text, time};
  }

  function setAction(entry, stateName, detail) {
    entry.li.dataset.state = stateName;
    entry.li.textContent = `${entry.time} ${entry.text}: ${detail}`;
  }

  // expect(status) says whether the controller's status shows the action done; null: the
  // status has no field for it (the DDS acknowledgment is then all there is).
  async function act(path, body, text, expect) {
    const entry = logAction(text);
    let answer, reply;
    try {
      answer = await fetch(`${path}?loop=${encodeURIComponent(state.loop)}`, {
        method: 'POST', body: JSON.stringify(body),
        headers: {'Content-Type': 'application/json', 'Authorization': `Bearer ${token()}`}});
      reply = await answer.json();
    } catch (e) {
      return setAction(entry, 'refused', `not sent: ${e.message}`);
    }
    if (!answer.ok) return setAction(entry, 'refused', `refused (${answer.status}): ${reply.error}`);
    const delivered = reply.acknowledged ? `delivered to ${reply.readers} readers` : `written, not acknowledged by every reader (${reply.readers})`;
    if (!expect) return setAction(entry, 'delivered', `${delivered}; the status has no field for this command`);
    setAction(entry, 'delivered', `${delivered}; waiting for the controller's status`);
    state.pending.push({entry, expect, delivered, deadline: Date.now() + ACK_TIMEOUT_MS});
    if (state.status) settlePending(state.status);
  }

  function settlePending(s) {
    state.pending = state.pending.filter((p) => {
      if (p.expect(s)) {
        setAction(p.entry, 'acknowledged', `${p.delivered}; acknowledged: the controller's status at sample ${s.last_seq} shows it`);
        return false;
      }
      if (Date.now() > p.deadline) {
        setAction(p.entry, 'unanswered', `${p.delivered}; NOT acknowledged: the controller's status did not show it within ${ACK_TIMEOUT_MS / 1000} s`);
        return false;
      }
      return true;
    });
  }

  function wireOperator() {
    const m = state.meta;
    $('setpoints').innerHTML = m.outputs.map((n, i) =>
      `<label>${n} set point <input type="number" step="any" id="setpoint-${i}" data-cv="${n}">${unitOf(m.units.outputs, i)}</label>`).join('');
    // A field the operator is editing no longer follows the status (else a status coming
    // in between would rewrite it under the typing); it follows again once applied.
    document.querySelectorAll('#setpoints input').forEach((f) => {
      for (const event of ['focus', 'input']) f.addEventListener(event, () => { f.dataset.touched = '1'; });
    });
    $('apply-setpoint').onclick = () => {
      const fields = m.outputs.map((n, i) => $(`setpoint-${i}`));
      const bad = fields.find((f) => f.value.trim() === '' || !Number.isFinite(Number(f.value)));
      if (bad) {
        const entry = logAction(`set points`);
        return setAction(entry, 'refused', `not sent: the ${bad.dataset.cv} set point is not a number`);
      }
      const values = fields.map((f) => Number(f.value));
      fields.forEach((f) => { delete f.dataset.touched; });
      act('/api/setpoint', {values}, `set points ${values.join(', ')}`,
        (s) => s.setpoint && values.every((v, i) => s.setpoint[i] === v));
    };
    const command = (id, name, expect) => { $(id).onclick = () => act('/api/command', {command: name}, name, expect); };
    command('learning-on', 'LEARNING_ON', (s) => s.learning === true);
    command('learning-off', 'LEARNING_OFF', (s) => s.learning === false);
    command('auto', 'AUTO', (s) => s.auto_mode === true);
    command('manual', 'MANUAL', (s) => s.auto_mode === false);
    command('save-weights', 'SAVE_WEIGHTS', null);
    command('reset-weights', 'RESET_WEIGHTS', null);
    if (m.read_only) {
      document.querySelectorAll('#operator button, #operator input').forEach((b) => { b.disabled = true; });
      $('operator').prepend(Object.assign(document.createElement('p'), {textContent: 'read-only page: this monitor sends no actions'}));
    }
  }

  async function loopPage() {
    rememberToken();
    state.loop = new URLSearchParams(location.search).get('id');
    $('back').href = '/' + location.hash;
    $('title').textContent = state.loop;
    document.title = `neurodmc: ${state.loop}`;
    try {
      state.meta = await getJson(`/api/meta?loop=${encodeURIComponent(state.loop)}`);
    } catch (e) {
      $('connection').textContent = e.message; $('connection').className = 'badge bad';
      return;
    }
    state.specs = chartSpecs();
    wireOperator();
    $('earlier').onclick = () => showHistory(firstShown() - HISTORY_SAMPLES);
    $('later').onclick = () => showHistory(firstShown() + HISTORY_SAMPLES);
    $('live').onclick = () => { state.view = 'live'; draw(); };
    setInterval(() => state.status && settlePending(state.status), 1000);
    connect();
  }

  return {loopList, loopPage, state, get drawn() { return state.drawn; }};
})();
