// The viewer's figures (issue 15's note): page weight (bytes, gzipped), the time from a map change
// to a page showing it (p50, p99 over every page's map events) and the live server's CPU while
// radar_emulator streams the default scene at 4x, with N pages open (Debian's chromium, headless,
// one tab per viewer: each its own /events stream and fetches) against none. Not a test: numbers.
//   node bench/viewer_load.mjs BUILD_DIR [PAGES=5] [SPEED=4]
import fs from 'node:fs';
import net from 'node:net';
import path from 'node:path';
import zlib from 'node:zlib';
import {spawn} from 'node:child_process';
import {createRequire} from 'node:module';
import {fileURLToPath} from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const build = path.resolve(process.argv[2] || path.join(root, 'build'));
const pages = Number(process.argv[3] || 5), speed = String(process.argv[4] || 4);
const bin = (name) => path.join(build, 'octo_server/apps', name);
const config = path.join(root, 'config/default.yaml');
const puppeteer = createRequire(path.join(root, 'octo_server/viewer/node_modules/index.js'))('puppeteer-core');
const work = fs.mkdtempSync('/tmp/omni_viewer_load_');
const children = [];
process.on('exit', () => { for (const c of children) try { c.kill('SIGKILL'); } catch {} });

const freePort = () => new Promise((resolve) => {
  const s = net.createServer().listen(0, '127.0.0.1', () => { const p = s.address().port; s.close(() => resolve(p)); });
});
function start(argv, log) {
  const c = spawn(argv[0], argv.slice(1), {stdio: ['ignore', 'pipe', 'pipe']});
  children.push(c);
  c.text = '';
  for (const s of [c.stdout, c.stderr]) s.on('data', (d) => { c.text += d; fs.appendFileSync(log, d); });
  c.done = new Promise((resolve) => c.on('exit', resolve));
  return c;
}
async function waitFor(pred, seconds) {
  for (let i = 0; i < seconds * 20; i++) { const v = pred(); if (v) return v; await new Promise((r) => setTimeout(r, 50)); }
  throw new Error('timed out');
}
const cpuSeconds = (pid) => {  // utime + stime of the process, seconds
  const f = fs.readFileSync(`/proc/${pid}/stat`, 'utf8').split(') ')[1].split(' ');
  return (Number(f[11]) + Number(f[12])) / 100;
};
const quantile = (xs, q) => { const s = [...xs].sort((a, b) => a - b); return s.length ? s[Math.min(s.length - 1, Math.floor(q * s.length))] : NaN; };

// One run: the server, `n` pages subscribed, then the emulator; the server's CPU while it streams.
async function run(n, browser) {
  const radar = `127.0.0.1:${await freePort()}`;
  const server = start([bin('octo_server'), '--config', config, '--source', `tcp:${radar}`, '--http', '127.0.0.1:0',
                        '--out', path.join(work, `live${n}`)], path.join(work, `server${n}.log`));
  const port = await waitFor(() => (server.text.match(/listening on http:\/\/127\.0\.0\.1:(\d+)/) || [])[1], 60);
  const url = `http://127.0.0.1:${port}/`;
  const tabs = [];
  for (let i = 0; i < n; i++) {
    const page = await browser.newPage();
    await page.goto(url, {waitUntil: 'load'});
    await page.waitForFunction(() => window.omniViewer && window.omniViewer.statusEvents > 0, {timeout: 120000});
    tabs.push(page);
  }
  const t0 = Date.now(), c0 = cpuSeconds(server.pid);
  const emulator = start([bin('radar_emulator'), '--config', config, '--listen', radar, '--speed', speed],
                         path.join(work, `emulator${n}.log`));
  await emulator.done;
  const status = async () => (await fetch(`${url}status`)).json();
  for (let s = await status(); !(s.source.state !== 'running' && s.source.mapping_done); s = await status())
    await new Promise((r) => setTimeout(r, 100));
  const wall = (Date.now() - t0) / 1000, cpu = cpuSeconds(server.pid) - c0;
  // Idle: the map no longer changes, status once a second to every page.
  const i0 = cpuSeconds(server.pid);
  await new Promise((r) => setTimeout(r, 10000));
  const idle = (cpuSeconds(server.pid) - i0) / 10;
  const latencies = [];
  for (const page of tabs) {
    latencies.push(...await page.evaluate(() => window.omniViewer.latenciesMs));
    await page.close();
  }
  const pageBytes = Buffer.from(await (await fetch(url)).arrayBuffer());
  server.kill('SIGTERM');
  await server.done;
  return {pages: n, stream_wall_s: wall, server_cpu_percent_streaming: 100 * cpu / wall,
          server_cpu_percent_idle: 100 * idle, map_events: latencies.length,
          map_to_page_ms_p50: quantile(latencies, 0.5), map_to_page_ms_p99: quantile(latencies, 0.99),
          page_kb: pageBytes.length / 1024, page_gzip_kb: zlib.gzipSync(pageBytes, {level: 9}).length / 1024};
}

const browser = await puppeteer.launch({
  executablePath: '/usr/bin/chromium', headless: true, userDataDir: path.join(work, 'chromium'),
  args: ['--no-sandbox', '--disable-gpu', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--no-first-run',
         '--disable-background-networking', '--disable-background-timer-throttling', '--disable-renderer-backgrounding',
         '--disable-backgrounding-occluded-windows'],
  defaultViewport: {width: 1600, height: 1200},
  protocolTimeout: 180000,
});
try {
  for (const n of [0, pages]) console.log(JSON.stringify(await run(n, browser)));
} finally {
  await browser.close();
  fs.rmSync(work, {recursive: true, force: true});
}
