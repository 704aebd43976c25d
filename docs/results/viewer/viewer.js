// lmm report's image viewer (apps/bench/report_html.h). It decodes the RGBE PNGs of images.js
// back to linear floats, draws the chosen render at the chosen exposure or its error map, reads
// pixels out, and records on <body data-lmm-*> what loaded, which the headless-browser test reads.
(function () {
  'use strict';
  // Filled by the page's first script (index.html's head), from before images.js ran.
  const errors = window.LMM_ERRORS || [];

  function decodeRgbe(uri, width, height) {
    return new Promise((resolve, reject) => {
      const img = new Image();
      img.onload = () => {
        if (img.naturalWidth !== 2 * width || img.naturalHeight !== height) {
          reject(new Error('an RGBE image is ' + img.naturalWidth + 'x' + img.naturalHeight +
                           ', expected ' + 2 * width + 'x' + height));
          return;
        }
        const canvas = document.createElement('canvas');
        canvas.width = 2 * width;
        canvas.height = height;
        const context = canvas.getContext('2d', {willReadFrequently: true});
        context.drawImage(img, 0, 0);
        const bytes = context.getImageData(0, 0, 2 * width, height).data;
        const values = new Float32Array(width * height * 3);
        for (let y = 0; y < height; ++y) {
          for (let x = 0; x < width; ++x) {
            const m = (y * 2 * width + x) * 4, e = (y * 2 * width + width + x) * 4;
            const o = (y * width + x) * 3;
            if (bytes[e] === 0) continue;
            const f = Math.pow(2, bytes[e] - 136);
            for (let k = 0; k < 3; ++k) values[o + k] = (bytes[m + k] + 0.5) * f;
          }
        }
        resolve(values);
      };
      img.onerror = () => reject(new Error('an RGBE image did not decode'));
      img.src = uri;
    });
  }

  function srgb8(v) {
    v = Math.min(1, Math.max(0, v));
    return Math.round(255 * (v <= 0.0031308 ? 12.92 * v : 1.055 * Math.pow(v, 1 / 2.4) - 0.055));
  }
  // The contact sheets' ramp (core/image_compare.cpp), in display values.
  const stops = [[0, 0, 0], [0.34, 0.06, 0.43], [0.73, 0.21, 0.33], [0.98, 0.55, 0.04],
                 [0.99, 1, 0.64]];
  function heat(t) {
    const x = Math.min(1, Math.max(0, t)) * (stops.length - 1);
    const i = Math.min(Math.floor(x), stops.length - 2), f = x - i;
    return stops[i].map((a, k) => Math.round(255 * (a + (stops[i + 1][k] - a) * f)));
  }
  const luminance = (v, o) => 0.2126 * v[o] + 0.7152 * v[o + 1] + 0.0722 * v[o + 2];

  const state = {config: 0, layer: 0, error: false, ev: 0};
  let configs = [];

  function draw() {
    const c = configs[state.config];
    if (!c) return;
    const canvas = document.getElementById('viewer-canvas');
    canvas.width = c.width;
    canvas.height = c.height;
    const context = canvas.getContext('2d');
    const out = context.createImageData(c.width, c.height);
    const scale = Math.pow(2, state.ev);
    const v = c.data[state.layer], ref = c.data[0];
    for (let p = 0; p < c.width * c.height; ++p) {
      let rgb;
      if (state.error) rgb = heat(Math.abs(luminance(ref, 3 * p) - luminance(v, 3 * p)) * scale / 0.1);
      else rgb = [srgb8(v[3 * p] * scale), srgb8(v[3 * p + 1] * scale), srgb8(v[3 * p + 2] * scale)];
      out.data.set([rgb[0], rgb[1], rgb[2], 255], 4 * p);
    }
    context.putImageData(out, 0, 0);
    document.querySelectorAll('#viewer-layers button').forEach((b) => {
      b.classList.toggle('active', Number(b.dataset.layer) === state.layer &&
                                   (b.dataset.error === '1') === state.error);
    });
    document.getElementById('viewer-ev').textContent = state.ev + ' EV';
  }

  function layerButtons() {
    const c = configs[state.config];
    const span = document.getElementById('viewer-layers');
    span.textContent = '';
    const add = (label, layer, error) => {
      const b = document.createElement('button');
      b.textContent = label;
      b.dataset.layer = layer;
      b.dataset.error = error ? '1' : '0';
      b.addEventListener('click', () => {
        state.layer = layer;
        state.error = error;
        draw();
      });
      span.appendChild(b);
    };
    c.layers.forEach((l, i) => add((i + 1) + ' ' + l.name, i, false));
    c.layers.forEach((l, i) => { if (i > 0) add('|' + c.layers[0].name + ' - ' + l.name + '|', i, true); });
  }

  function readout(event) {
    const c = configs[state.config];
    const canvas = event.target;
    const x = Math.floor(event.offsetX * c.width / canvas.clientWidth);
    const y = Math.floor(event.offsetY * c.height / canvas.clientHeight);
    if (x < 0 || y < 0 || x >= c.width || y >= c.height) return;
    const o = 3 * (y * c.width + x);
    const lines = ['pixel ' + x + ', ' + y + ' (of ' + c.width + 'x' + c.height + ')'];
    c.layers.forEach((l, i) => {
      const v = c.data[i];
      lines.push(l.name.padEnd(22) + [v[o], v[o + 1], v[o + 2]].map((a) => a.toPrecision(4)).join('  ') +
                 (i > 0 ? '   |diff| luminance ' +
                          Math.abs(luminance(c.data[0], o) - luminance(v, o)).toPrecision(3) : ''));
    });
    document.getElementById('viewer-readout').textContent = lines.join('\n');
  }

  async function main() {
    const body = document.body;
    try {
      const images = Array.from(document.images);
      await Promise.all(images.map((i) => i.complete ? null : new Promise((done) => {
        i.addEventListener('load', done);
        i.addEventListener('error', done);
      })));
      const broken = images.filter((i) => !(i.complete && i.naturalWidth > 0))
                           .map((i) => i.getAttribute('src'));
      const probe = window.LMM_PROBE;
      const decoded = await decodeRgbe(probe.uri, probe.width, probe.height);
      let probeOk = true;
      for (let p = 0; p < probe.width; ++p) {
        const want = probe.values.slice(3 * p, 3 * p + 3);
        const largest = Math.max(...want);
        for (let k = 0; k < 3; ++k)
          if (Math.abs(decoded[3 * p + k] - want[k]) > largest / 128) probeOk = false;
      }
      configs = window.LMM_CONFIGS || [];
      let layers = 0;
      for (const c of configs) {
        c.data = [];
        for (const l of c.layers) {
          c.data.push(await decodeRgbe(l.uri, c.width, c.height));
          ++layers;
        }
      }
      const select = document.getElementById('viewer-config');
      configs.forEach((c, i) => {
        const option = document.createElement('option');
        option.value = i;
        option.textContent = c.title;
        select.appendChild(option);
      });
      select.addEventListener('change', () => {
        state.config = Number(select.value);
        state.layer = 0;
        state.error = false;
        layerButtons();
        draw();
      });
      const exposure = document.getElementById('viewer-exposure');
      exposure.addEventListener('input', () => {
        state.ev = Number(exposure.value);
        draw();
      });
      document.getElementById('viewer-canvas').addEventListener('mousemove', readout);
      document.addEventListener('keydown', (e) => {
        const c = configs[state.config];
        if (!c) return;
        const n = Number(e.key);
        if (n >= 1 && n <= c.layers.length) {
          state.layer = n - 1;
          state.error = false;
        } else if (e.key === 'e' && state.layer > 0) {
          state.error = !state.error;
        } else {
          return;
        }
        draw();
      });
      if (configs.length) {
        layerButtons();
        draw();
      }
      body.dataset.lmmImages = String(images.length);
      body.dataset.lmmBroken = broken.join(' ');
      body.dataset.lmmLayers = String(layers);
      body.dataset.lmmProbe = probeOk ? 'ok' : 'wrong';
      body.dataset.lmmErrors = errors.join(' | ');
      body.dataset.lmmStatus =
          broken.length === 0 && probeOk && errors.length === 0 ? 'ok' : 'error';
    } catch (e) {
      errors.push(String((e && e.message) || e));
      body.dataset.lmmErrors = errors.join(' | ');
      body.dataset.lmmStatus = 'error';
    }
  }
  if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', main);
  else main();
})();
