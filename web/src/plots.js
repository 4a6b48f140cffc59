// The sensor plots (uPlot): one per chosen column, the current run against t with the
// earlier runs of this model when "with earlier runs" is on.
import uPlot from 'uplot';
import { app, $ } from './app.js';

export function addPlot(column) {
  if (!column || app.plots.some((p) => p.column === column)) return;
  const el = document.createElement('div');
  el.className = 'plot';
  const close = document.createElement('button');
  close.className = 'close';
  close.textContent = '×';
  el.append(close);
  $('plots').append(el);
  const p = { column, el, chart: null, series: 0 };
  close.onclick = () => removePlot(p);
  app.plots.push(p);
  updatePlots();
}

export function removePlot(p) {
  p.chart?.destroy();
  p.el.remove();
  app.plots = app.plots.filter((x) => x !== p);
}

// Each plot: the column of the current run against t, with the earlier runs of this model
// (other formulations, say) when "with earlier runs" is on.
export function updatePlots() {
  const runs = [];
  if ($('compare').checked) for (const h of app.history[app.model] ?? []) runs.push(h);
  if (app.result) runs.push({ run: app.run, label: app.runLabel, result: app.result });
  for (const p of app.plots) {
    const have = runs.filter((r) => r.result?.[p.column]);
    if (!have.length) continue;
    // One x axis: the union of the runs' times (uPlot aligns series on it).
    const ts = [...new Set(have.flatMap((r) => r.result.t))].sort((a, b) => a - b);
    const data = [ts];
    for (const r of have) {
      const at = new Map(r.result.t.map((t, i) => [t, r.result[p.column][i]]));
      data.push(ts.map((t) => (at.has(t) ? at.get(t) : null)));
    }
    const palette = ['#999', '#e07b00', '#2e7d32', '#2f6fd6'];
    if (!p.chart || p.series !== have.length) {
      p.chart?.destroy();
      p.chart = new uPlot({
        title: p.column, width: 420, height: 180,
        scales: { x: { time: false } },
        series: [{ label: 't (s)' }, ...have.map((r, i) => ({
          label: `${r.run} ${r.label}`, stroke: i === have.length - 1 ? '#c62828' : palette[i % palette.length],
          spanGaps: true,
        }))],
      }, data, p.el);
      p.series = have.length;
    } else {
      p.chart.setData(data);
    }
    p.points = data[data.length - 1].length;
  }
}

export function wirePlots() {
  $('add-plot').onclick = () => addPlot($('column').value);
  $('compare').onchange = () => { for (const p of app.plots) { p.chart?.destroy(); p.chart = null; } updatePlots(); };
}
