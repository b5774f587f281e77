// The status panel: the live server's GET /status (or an offline run's summary) as a table.

const fmt = (v, digits = 1) => (v === null || v === undefined ? '–' : typeof v === 'number' && !Number.isInteger(v) ? v.toFixed(digits) : String(v));

// Rows [label, value] grouped by heading, from the live status JSON.
function liveRows(s) {
  const f = s.frames || {}, r = s.rates || {}, l = s.latency_ms || {}, q = s.queue || {}, src = s.source || {};
  const rows = [
    ['Source'], ['state', src.state], ['uri', src.uri], ['error', src.error || ''], ['data', `${fmt(src.data_s)} s`],
    ['Frames'], ['received', f.received], ['processed', f.processed], ['dropped', f.dropped],
    ['mapping errors', f.mapping_errors],
    ['Rates'], ['received /s', fmt(r.received_per_s)], ['processed /s', fmt(r.processed_per_s)],
    ['Latency'], ['p50', `${fmt(l.p50, 2)} ms`], ['p99', `${fmt(l.p99, 2)} ms`],
    ['Queue'], ['depth', `${fmt(q.depth)} / ${fmt(q.capacity)}`], ['high water', q.high_water],
  ];
  if (s.link) {
    rows.push(['Link'], ['connected', String(s.link.connected)], ['packets', s.link.packets],
              ['rejected', s.link.rejected], ['disconnects', s.link.disconnects],
              ['sweeps without pose', s.link.sweeps_without_pose], ['last error', s.link.last_error || '']);
  }
  if (s.map) rows.push(['Map'], ['version', s.map.version], ['nodes', s.map.nodes], ['resolution', `${s.map.resolution_m} m`]);
  if (s.events) rows.push(['Viewers'], ['connected', s.events.clients], ['dropped (slow)', s.events.dropped_slow]);
  if (s.saves) rows.push(['Saves'], ['count', s.saves.count], ['last', s.saves.last_prefix || ''], ['last error', s.saves.last_error || '']);
  return rows;
}

// Rows of a flat or nested summary object.
function summaryRows(summary) {
  const rows = [];
  for (const [group, value] of Object.entries(summary || {})) {
    if (value && typeof value === 'object' && !Array.isArray(value)) {
      rows.push([group]);
      for (const [k, v] of Object.entries(value)) rows.push([k, typeof v === 'object' ? JSON.stringify(v) : fmt(v, 3)]);
    } else {
      rows.push([group, fmt(value, 3)]);
    }
  }
  return rows;
}

export function showStatus(table, status, isSummary = false) {
  const rows = isSummary ? summaryRows(status) : liveRows(status);
  table.replaceChildren(...rows.map((row) => {
    const tr = document.createElement('tr');
    if (row.length === 1) tr.className = 'group';
    for (const cell of row.length === 1 ? [row[0]] : row) {
      const td = document.createElement('td');
      td.textContent = cell === undefined ? '–' : String(cell);
      if (row.length === 1) td.colSpan = 2;
      tr.appendChild(td);
    }
    return tr;
  }));
}
