// Drives Debian's chromium (headless, through puppeteer-core: it never downloads a browser of its
// own) through the viewer, for tests/e2e/test_viewer_browser.cpp, which starts the servers, picks
// the view and checks the screenshots this script saves. Usage:
//   node viewer_check.mjs JOB.json
// JOB: {"node_modules", "chromium", "user_data_dir", "out_dir", "view": {"cx", "cy", "s"}, "live_url" | null,
//       "save_prefix", "html_file" | null, "min_versions"}
// Writes OUT_DIR/result.json: {"console_errors", "live": {...}, "offline": {...}} and the
// screenshots live_slice.png, live_voxels.png, offline_slice.png, offline_voxels.png.
// Exits 0 when it could run every step (the C++ test judges the results), 1 otherwise.
import fs from 'node:fs';
import path from 'node:path';
import {createRequire} from 'node:module';

const job = JSON.parse(fs.readFileSync(process.argv[2], 'utf8'));
// puppeteer-core from the viewer's node_modules (octo_server/viewer/package-lock.json).
const puppeteer = createRequire(path.join(job.node_modules, 'index.js'))('puppeteer-core');
const result = {console_errors: [], live: null, offline: null};
const out = (name) => path.join(job.out_dir, name);
const save = () => fs.writeFileSync(out('result.json'), JSON.stringify(result, null, 2));

const browser = await puppeteer.launch({
  executablePath: job.chromium,
  headless: true,
  userDataDir: job.user_data_dir,
  args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
         '--disable-component-update', '--disable-sync', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
         '--window-size=1600,1200'],
  defaultViewport: {width: 1600, height: 1200, deviceScaleFactor: 1},
  protocolTimeout: 180000,
});
// Whatever happens, the browser goes with this script (the C++ test also kills its process group).
const quit = async (code) => {
  save();
  await browser.close().catch(() => {});
  process.exit(code);
};
process.on('unhandledRejection', (e) => { result.failure = String(e && e.stack || e); quit(1); });

function watch(page, label) {
  page.on('console', (m) => { if (m.type() === 'error') result.console_errors.push(`${label}: ${m.text()}`); });
  page.on('pageerror', (e) => result.console_errors.push(`${label}: ${e.message}`));
}

async function screenshots(page, prefix) {
  await page.evaluate((v) => window.omniViewer.setView(v.cx, v.cy, v.s), job.view);
  await (await page.$('#slice')).screenshot({path: out(`${prefix}_slice.png`)});
  await (await page.$('#voxels')).screenshot({path: out(`${prefix}_voxels.png`)});
}

try {
  if (job.live_url) {
    const page = await browser.newPage();
    watch(page, 'live');
    page.on('dialog', (d) => d.accept());
    await page.goto(job.live_url, {waitUntil: 'load'});
    // Subscribed and greeted: the test starts the radar now, so the page sees the map grow.
    await page.waitForFunction(() => window.omniViewer && window.omniViewer.statusEvents > 0, {timeout: 120000});
    console.log('page ready');
    // Until the source ended, everything is mapped and the views show the final version.
    await page.waitForFunction(() => {
      const v = window.omniViewer, s = v && v.lastStatus;
      return s && s.source.state !== 'running' && s.source.mapping_done && v.shownVersion === s.map.version &&
             v.versionsSeen.length > 0 && v.versionsSeen[v.versionsSeen.length - 1] === s.map.version;
    }, {timeout: 240000, polling: 200});
    await screenshots(page, 'live');
    await page.type('#save-prefix', job.save_prefix);
    await page.click('#save');
    await page.waitForFunction(() => window.omniViewer.lastSave, {timeout: 120000});
    result.live = await page.evaluate(() => {
      const v = window.omniViewer;
      return {versions_seen: v.versionsSeen, shown_version: v.shownVersion, refreshes: v.refreshes,
              latencies_ms: v.latenciesMs, status_events: v.statusEvents, save: v.lastSave,
              voxels_drawn: v.voxels ? v.voxels.count : -1, webgl_frames: v.voxels ? v.voxels.frames : -1,
              slice_draws: v.slice.draws, final_status: v.lastStatus};
    });
    await page.close();
  }
  if (job.html_file) {
    const page = await browser.newPage();
    watch(page, 'offline');
    // The network is off, and any request other than the file itself and its data: URLs is refused and counted.
    await page.setOfflineMode(true);
    const requests = [];
    await page.setRequestInterception(true);
    page.on('request', (r) => {
      const u = r.url();
      if (u.startsWith('data:') || u.startsWith('blob:') || u === `file://${job.html_file}`) return r.continue();
      requests.push(u);
      return r.abort();
    });
    await page.goto(`file://${job.html_file}`, {waitUntil: 'load'});
    await page.waitForFunction(() => window.omniViewer && (window.omniViewer.ready || window.omniViewer.error),
                               {timeout: 120000});
    await screenshots(page, 'offline');
    result.offline = await page.evaluate(() => {
      const v = window.omniViewer;
      return {ready: v.ready, error: v.error, mode: v.mode, voxels_drawn: v.voxels ? v.voxels.count : -1,
              webgl_frames: v.voxels ? v.voxels.frames : -1, figures: document.querySelectorAll('#figures img').length};
    });
    result.offline.refused_requests = requests;
    await page.close();
  }
} catch (e) {
  result.failure = String(e && e.stack || e);
  await quit(1);
}
await quit(0);
