// Drives Debian's chromium (headless, over the DevTools protocol) or Debian's firefox-esr (over
// WebDriver BiDi, on a private Xvfb display: headless Firefox has no WebGL here) through the
// viewer with puppeteer-core, which never downloads a browser of its own; for
// tests/e2e/test_viewer_browser.cpp, which starts the servers, picks the view and checks the
// screenshots this script saves. Usage:
//   node viewer_check.mjs JOB.json
// JOB: {"node_modules", "browser": "chromium" | "firefox", "executable", "user_data_dir", "out_dir",
//       "view": {"cx", "cy", "s"}, "live_url" | null, "save_prefix", "html_file" | null}
// Writes OUT_DIR/result.json: {"browser", "console_errors", "live": {...}, "offline": {...},
// "saved": {...}} and the screenshots live_slice.png, live_voxels.png, live_voxels_intensity.png,
// offline_slice.png, offline_voxels.png, saved_slice.png, saved_voxels.png (saved: the PREFIX.html
// the save button wrote, opened as a file). Exits 0 when it could run every step (the C++ test judges the results), 1 otherwise.
import fs from 'node:fs';
import path from 'node:path';
import {spawn} from 'node:child_process';
import {createRequire} from 'node:module';

const job = JSON.parse(fs.readFileSync(process.argv[2], 'utf8'));
// puppeteer-core from the viewer's node_modules (octo_server/viewer/package-lock.json).
const puppeteer = createRequire(path.join(job.node_modules, 'index.js'))('puppeteer-core');
const firefox = job.browser === 'firefox';
const result = {browser: job.browser, console_errors: [], live: null, offline: null, saved: null};
const out = (name) => path.join(job.out_dir, name);
const save = () => fs.writeFileSync(out('result.json'), JSON.stringify(result, null, 2));

// A private X display for Firefox (Xvfb picks a free display number and writes it to fd 3), so that
// its WebGL gets Mesa's software GL (llvmpipe); it dies with this script's process group.
async function startXvfb() {
  const xvfb = spawn('/usr/bin/Xvfb', ['-displayfd', '3', '-screen', '0', '1600x1200x24', '-nolisten', 'tcp'],
                     {stdio: ['ignore', 'ignore', 'inherit', 'pipe']});
  const display = await new Promise((resolve, reject) => {
    let text = '';
    xvfb.stdio[3].on('data', (d) => {
      text += d;
      if (text.includes('\n')) resolve(`:${text.trim()}`);
    });
    xvfb.on('exit', (code) => reject(new Error(`Xvfb exited (${code}) before it had a display`)));
    setTimeout(() => reject(new Error('Xvfb gave no display in 60 s')), 60000);
  });
  return {xvfb, display};
}

const x = firefox ? await startXvfb() : null;
const viewport = {width: 1600, height: 1200, deviceScaleFactor: 1};
const browser = firefox
  ? await puppeteer.launch({
      browser: 'firefox',
      executablePath: job.executable,
      headless: false,
      userDataDir: job.user_data_dir,
      env: {...process.env, DISPLAY: x.display, MOZ_HEADLESS: '', LIBGL_ALWAYS_SOFTWARE: '1'},
      args: ['--width=1600', '--height=1200'],
      // No network chatter of its own (updates, telemetry, remote settings), WebGL on software GL.
      extraPrefsFirefox: {'webgl.force-enabled': true, 'app.update.enabled': false, 'toolkit.telemetry.enabled': false,
                          'datareporting.policy.dataSubmissionEnabled': false, 'browser.safebrowsing.malware.enabled': false,
                          'browser.safebrowsing.phishing.enabled': false, 'network.captive-portal-service.enabled': false},
      defaultViewport: viewport,
      protocolTimeout: 180000,
    })
  : await puppeteer.launch({
      executablePath: job.executable,
      headless: true,
      userDataDir: job.user_data_dir,
      args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
             '--disable-component-update', '--disable-sync', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
             '--window-size=1600,1200'],
      defaultViewport: viewport,
      protocolTimeout: 180000,
    });
// Whatever happens, the browser goes with this script (the C++ test also kills its process group).
const quit = async (code) => {
  save();
  await browser.close().catch(() => {});
  if (x) x.xvfb.kill('SIGKILL');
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

// Opens a PREFIX.html as a file and takes the screenshots LABEL_slice.png, LABEL_voxels.png.
async function openFile(htmlFile, label) {
  const page = await browser.newPage();
  watch(page, label);
  // The network is off (Chromium; WebDriver BiDi has no offline mode, so in Firefox the refusal
  // below is the network), and any request other than the file itself and its data: URLs is
  // refused and counted.
  if (!firefox) await page.setOfflineMode(true);
  const requests = [];
  await page.setRequestInterception(true);
  page.on('request', (r) => {
    const u = r.url();
    if (u.startsWith('data:') || u.startsWith('blob:') || u === `file://${htmlFile}`) return r.continue();
    requests.push(u);
    return r.abort();
  });
  await page.goto(`file://${htmlFile}`, {waitUntil: 'load'});
  await page.waitForFunction(() => window.omniViewer && (window.omniViewer.ready || window.omniViewer.error),
                             {timeout: 120000});
  await screenshots(page, label);
  const r = await page.evaluate(() => {
    const v = window.omniViewer;
    return {ready: v.ready, error: v.error, mode: v.mode, title: document.getElementById('title').textContent,
            voxels_drawn: v.voxels ? v.voxels.count : -1, webgl_frames: v.voxels ? v.voxels.frames : -1,
            path_poses: v.slice.poses ? v.slice.poses.length : -1, figures: document.querySelectorAll('#figures img').length};
  });
  r.refused_requests = requests;
  await page.close();
  return r;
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
    // The same 3D view coloured by echo intensity (the page's toggle), then back to height.
    const heightRange = await page.evaluate(() => window.omniViewer.voxels.range);
    await page.select('#colour-by', 'intensity');
    await page.waitForFunction(() => window.omniViewer.voxels.colourBy === 'intensity', {timeout: 60000});
    await (await page.$('#voxels')).screenshot({path: out('live_voxels_intensity.png')});
    const intensity = await page.evaluate(() => ({range: window.omniViewer.voxels.range,
                                                  note: document.getElementById('voxel-note').textContent}));
    await page.select('#colour-by', 'height');
    const colourModes = {height_range: heightRange, intensity_range: intensity.range, intensity_note: intensity.note,
                         back_to: await page.evaluate(() => window.omniViewer.voxels.colourBy)};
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
    result.live.colour_modes = colourModes;
    await page.close();
  }
  if (job.html_file) result.offline = await openFile(job.html_file, 'offline');
  // The page the save button wrote beside its save set (PREFIX.html of a live save).
  if (result.live) result.saved = await openFile(`${result.live.save.prefix}.html`, 'saved');
} catch (e) {
  result.failure = String(e && e.stack || e);
  await quit(1);
}
await quit(0);
