// bixels view: the page. It loads the samples and the C++ core's region tables (served as
// data.bin, or embedded in an exported page), uploads them as textures once, and draws
// every frame with one fragment shader (display.frag). The view lives in the URL fragment:
// #x=X&y=Y&zoom=Z puts sample point (X, Y) at the canvas centre with Z screen pixels per
// sample; &transfer=none shows stored values as they are; &boundaries=1 draws the
// boundary graph; &split=1 shows the left half without boundaries (plain bilinear).
"use strict";
(() => {
  const canvas = document.getElementById("view");
  const hud = document.getElementById("hud");
  const message = document.getElementById("message");
  // Beyond 1024 screen pixels a sample, float32 sample coordinates (the shader's) of a large
  // image no longer tell neighbouring screen pixels apart.
  const MIN_ZOOM = 1 / 64, MAX_ZOOM = 1024;
  const api = (window.bixelsView = { frames: 0, drawnHash: null, error: null });
  const state = { x: 0, y: 0, zoom: 1, transfer: "srgb", boundaries: false, split: false };
  api.state = state;

  function fail(text) {
    api.error = text;
    message.textContent = text;
    message.style.display = "flex";
    document.body.dataset.state = "error";
  }

  // --- data --------------------------------------------------------------------------
  function decodeBase64(text) {
    if (Uint8Array.fromBase64) return Uint8Array.fromBase64(text);
    const table = new Uint8Array(128);
    const letters = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    for (let i = 0; i < 64; ++i) table[letters.charCodeAt(i)] = i;
    let end = text.length;
    while (end > 0 && text[end - 1] === "=") --end;
    const out = new Uint8Array(Math.floor((end * 3) / 4));
    let o = 0, bits = 0, acc = 0;
    for (let i = 0; i < end; ++i) {
      acc = (acc << 6) | table[text.charCodeAt(i)];
      bits += 6;
      if (bits >= 8) {
        bits -= 8;
        out[o++] = (acc >> bits) & 0xff;
      }
    }
    return out;
  }

  async function loadBlob() {
    const embedded = document.getElementById("bixels-data");
    if (embedded) {
      const packed = decodeBase64(embedded.textContent.trim());
      const stream = new Blob([packed]).stream().pipeThrough(new DecompressionStream("deflate"));
      return new Response(stream).arrayBuffer();
    }
    const response = await fetch("data.bin");
    if (!response.ok) throw new Error(`could not load the image data: ${response.status} ${response.statusText}`);
    return response.arrayBuffer();
  }

  // Layout (bixels/view.py): a little-endian uint32 header length, the JSON header, then
  // the arrays at the byte offsets it gives, counted from the header's end.
  function parseBlob(buffer) {
    const length = new DataView(buffer).getUint32(0, true);
    const header = JSON.parse(new TextDecoder().decode(new Uint8Array(buffer, 4, length)));
    const base = 4 + length;
    const floats = (name, count) => new Float32Array(buffer, base + header.offsets[name], count);
    const count = header.width * header.height * header.channels;
    header.samples = header.sample_type === "half"
      ? new Uint16Array(buffer, base + header.offsets.samples, count) : floats("samples", count);
    header.tiles = new Int32Array(buffer, base + header.offsets.tiles, header.tiles_x * header.tiles_y);
    header.records = floats("records", header.record_count * header.texels_per_record * 4);
    return header;
  }

  // --- GL ------------------------------------------------------------------------------
  const gl = canvas.getContext("webgl2", { antialias: false, alpha: false, preserveDrawingBuffer: true });
  let program = null, uniforms = {}, data = null;

  function texture(unit, internal, format, type, width, height, pixels) {
    const t = gl.createTexture();
    gl.activeTexture(gl.TEXTURE0 + unit);
    gl.bindTexture(gl.TEXTURE_2D, t);
    gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1);
    gl.texImage2D(gl.TEXTURE_2D, 0, internal, width, height, 0, format, type, pixels);
    for (const [p, v] of [[gl.TEXTURE_MIN_FILTER, gl.NEAREST], [gl.TEXTURE_MAG_FILTER, gl.NEAREST],
                          [gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE], [gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE]])
      gl.texParameteri(gl.TEXTURE_2D, p, v);
    return t;
  }

  function compile(type, source) {
    const s = gl.createShader(type);
    gl.shaderSource(s, source);
    gl.compileShader(s);
    if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error("shader: " + gl.getShaderInfoLog(s));
    return s;
  }

  function setUp(h) {
    if (h.filter !== "box")
      throw new Error(`the page filters with the box, the library's default is ${h.filter}`);
    const largest = gl.getParameter(gl.MAX_TEXTURE_SIZE);
    if (h.width > largest || h.height > largest)
      throw new Error(`this image has ${h.width} x ${h.height} samples, more than the ${largest} ` +
                      `a side this browser's WebGL2 takes in one texture: ` +
                      `view a crop of it, or a smaller copy (bixels resize)`);
    const texels = h.record_count * h.texels_per_record;
    const recordWidth = Math.max(1, Math.min(largest, 4096, texels));
    const recordRows = Math.max(1, Math.ceil(texels / recordWidth));
    if (recordRows > largest)
      throw new Error(`this image has ${h.record_count} boundary tiles, more than one texture ` +
                      `of this browser's WebGL2 holds`);
    const records = new Float32Array(recordWidth * recordRows * 4);
    records.set(h.records);
    const grey = h.channels === 1, half = h.sample_type === "half";
    const internal = half ? (grey ? gl.R16F : gl.RGB16F) : (grey ? gl.R32F : gl.RGB32F);
    texture(0, internal, grey ? gl.RED : gl.RGB, half ? gl.HALF_FLOAT : gl.FLOAT, h.width, h.height, h.samples);
    const tiles = h.tiles.length ? h.tiles : new Int32Array([-1]);
    texture(1, gl.R32I, gl.RED_INTEGER, gl.INT, Math.max(h.tiles_x, 1), Math.max(h.tiles_y, 1), tiles);
    texture(2, gl.RGBA32F, gl.RGBA, gl.FLOAT, recordWidth, recordRows, records);
    if (gl.getError() === gl.OUT_OF_MEMORY)
      throw new Error(`the GPU has no room for this image's ${h.width} x ${h.height} samples: ` +
                      `view a crop of it, or a smaller copy (bixels resize)`);

    const defines = `#version 300 es
#define CHANNELS ${h.channels}
#define HEADER_TEXELS ${h.header_texels}
#define MAX_REGIONS ${h.max_regions}
#define Q ${h.supersample}
#define MAX_AXIS 34
`;
    const vertex = `#version 300 es
void main() { gl_Position = vec4(float((gl_VertexID & 1) * 4 - 1), float((gl_VertexID >> 1) * 4 - 1), 0.0, 1.0); }`;
    program = gl.createProgram();
    gl.attachShader(program, compile(gl.VERTEX_SHADER, vertex));
    gl.attachShader(program, compile(gl.FRAGMENT_SHADER, defines + document.getElementById("bixels-shader").textContent));
    gl.linkProgram(program);
    if (!gl.getProgramParameter(program, gl.LINK_STATUS)) throw new Error("shader: " + gl.getProgramInfoLog(program));
    gl.useProgram(program);
    for (const name of ["u_samples", "u_tiles", "u_records", "u_size", "u_record_width", "u_canvas", "u_centre",
                        "u_zoom", "u_paper", "u_srgb", "u_boundaries", "u_split"])
      uniforms[name] = gl.getUniformLocation(program, name);
    gl.uniform1i(uniforms.u_samples, 0);
    gl.uniform1i(uniforms.u_tiles, 1);
    gl.uniform1i(uniforms.u_records, 2);
    gl.uniform2i(uniforms.u_size, h.width, h.height);
    gl.uniform1i(uniforms.u_record_width, recordWidth);
    gl.uniform1i(uniforms.u_paper, h.model === "paper" ? 1 : 0);
    gl.bindVertexArray(gl.createVertexArray());
  }

  // --- the view ------------------------------------------------------------------------
  function fit() {
    state.zoom = Math.min(canvas.width / data.width, canvas.height / data.height);
    state.x = (data.width - 1) / 2;
    state.y = (data.height - 1) / 2;
  }

  function number(v) { return String(Math.round(v * 1e6) / 1e6); }
  function fragment() {
    let f = `x=${number(state.x)}&y=${number(state.y)}&zoom=${number(state.zoom)}`;
    if (state.transfer !== "srgb") f += `&transfer=${state.transfer}`;
    if (state.boundaries) f += "&boundaries=1";
    if (state.split) f += "&split=1";
    return f;
  }

  function readFragment() {
    const p = new URLSearchParams(location.hash.slice(1));
    const x = parseFloat(p.get("x")), y = parseFloat(p.get("y")), zoom = parseFloat(p.get("zoom"));
    if (isFinite(x) && isFinite(y) && zoom > 0) {
      state.x = x;
      state.y = y;
      state.zoom = zoom;
    } else {
      fit();
    }
    state.transfer = p.get("transfer") === "none" ? "none" : "srgb";
    state.boundaries = p.get("boundaries") === "1";
    state.split = p.get("split") === "1";
  }

  function changed() {  // after an interaction: the URL follows the view
    history.replaceState(null, "", "#" + fragment());
    requestDraw();
  }

  function resize() {
    const dpr = window.devicePixelRatio || 1;
    canvas.width = Math.max(1, Math.round(canvas.clientWidth * dpr));
    canvas.height = Math.max(1, Math.round(canvas.clientHeight * dpr));
  }

  let cursor = null;  // device pixels
  function showHud() {
    const z = state.zoom;  // three significant digits, whole numbers from 100
    let text = `zoom ${z >= 100 ? Math.round(z) : Number(z.toPrecision(3))}x`;
    if (cursor) {
      const [px, py] = samplePoint(cursor[0], cursor[1]);
      text += `   sample (${px.toFixed(2)}, ${py.toFixed(2)})`;
    }
    text += `   ${data.width} x ${data.height} ${data.model}` + (state.transfer === "none" ? "   transfer none" : "");
    if (state.split) text += "   left: plain bilinear | right: bixels";
    hud.textContent = text;
  }

  // The sample point at device pixel position (u, v) of the canvas, from its top left.
  function samplePoint(u, v) {
    return [state.x + (u - canvas.width / 2) / state.zoom, state.y + (v - canvas.height / 2) / state.zoom];
  }
  api.samplePoint = samplePoint;

  function drawNow() {
    gl.viewport(0, 0, canvas.width, canvas.height);
    gl.uniform2f(uniforms.u_canvas, canvas.width, canvas.height);
    gl.uniform2f(uniforms.u_centre, state.x, state.y);
    gl.uniform1f(uniforms.u_zoom, state.zoom);
    gl.uniform1i(uniforms.u_srgb, state.transfer === "srgb" ? 1 : 0);
    gl.uniform1i(uniforms.u_boundaries, state.boundaries ? 1 : 0);
    gl.uniform1f(uniforms.u_split, state.split ? Math.floor(canvas.width / 2) : -1);
    gl.drawArrays(gl.TRIANGLES, 0, 3);
  }

  let pending = false;
  function requestDraw() {
    if (pending) return;
    pending = true;
    requestAnimationFrame(() => {
      pending = false;
      drawNow();
      api.frames += 1;
      api.drawnHash = location.hash;
      showHud();
      document.body.dataset.state = "ready";
    });
  }

  // Frames per second of n frames drawn back to back, each waited for.
  api.benchmark = (n) => {
    const pixel = new Uint8Array(4);
    const t0 = performance.now();
    for (let i = 0; i < n; ++i) {
      drawNow();
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
    }
    return (n * 1000) / (performance.now() - t0);
  };

  function zoomAbout(u, v, factor) {
    const [px, py] = samplePoint(u, v);
    state.zoom = Math.min(MAX_ZOOM, Math.max(MIN_ZOOM, state.zoom * factor));
    state.x = px - (u - canvas.width / 2) / state.zoom;
    state.y = py - (v - canvas.height / 2) / state.zoom;
    changed();
  }

  function listen() {
    const dpr = () => window.devicePixelRatio || 1;
    canvas.addEventListener("wheel", (e) => {
      e.preventDefault();
      const step = e.deltaMode === 1 ? 0.05 : e.deltaMode === 2 ? 1 : 0.002;
      zoomAbout(e.offsetX * dpr(), e.offsetY * dpr(), Math.exp(-e.deltaY * step));
    }, { passive: false });
    const pointers = new Map();
    canvas.addEventListener("pointerdown", (e) => {
      try { canvas.setPointerCapture(e.pointerId); } catch (_) { /* a synthetic pointer */ }
      pointers.set(e.pointerId, [e.offsetX * dpr(), e.offsetY * dpr()]);
      canvas.classList.add("dragging");
    });
    const release = (e) => {
      pointers.delete(e.pointerId);
      if (!pointers.size) canvas.classList.remove("dragging");
    };
    canvas.addEventListener("pointerup", release);
    canvas.addEventListener("pointercancel", release);
    canvas.addEventListener("pointermove", (e) => {
      const now = [e.offsetX * dpr(), e.offsetY * dpr()];
      cursor = now;
      const before = pointers.get(e.pointerId);
      if (!before) { if (data) showHud(); return; }
      if (pointers.size === 1) {
        state.x -= (now[0] - before[0]) / state.zoom;
        state.y -= (now[1] - before[1]) / state.zoom;
      } else if (pointers.size === 2) {  // pinch: zoom by the spread, about the midpoint
        const [other] = [...pointers].filter(([id]) => id !== e.pointerId).map(([, p]) => p);
        const spread = (a) => Math.hypot(a[0] - other[0], a[1] - other[1]);
        const mid = (a) => [(a[0] + other[0]) / 2, (a[1] + other[1]) / 2];
        const [mx, my] = mid(before), [nx, ny] = mid(now);
        const [px, py] = samplePoint(mx, my);
        if (spread(before) > 0) state.zoom = Math.min(MAX_ZOOM, Math.max(MIN_ZOOM, state.zoom * spread(now) / spread(before)));
        state.x = px - (nx - canvas.width / 2) / state.zoom;
        state.y = py - (ny - canvas.height / 2) / state.zoom;
      }
      pointers.set(e.pointerId, now);
      changed();
    });
    canvas.addEventListener("pointerleave", () => { cursor = null; if (data) showHud(); });
    window.addEventListener("keydown", (e) => {
      if (e.ctrlKey || e.metaKey || e.altKey) return;
      const centre = [canvas.width / 2, canvas.height / 2];
      switch (e.key) {
        case "1": {  // one screen pixel per sample, samples on pixel centres
          state.zoom = 1;
          state.x = Math.round(state.x + 0.5 - canvas.width / 2) - 0.5 + canvas.width / 2;
          state.y = Math.round(state.y + 0.5 - canvas.height / 2) - 0.5 + canvas.height / 2;
          break;
        }
        case "f": fit(); break;
        case "+": case "=": zoomAbout(centre[0], centre[1], 2); return;
        case "-": zoomAbout(centre[0], centre[1], 0.5); return;
        case "b": state.boundaries = !state.boundaries; break;
        case "s": state.split = !state.split; break;
        case "t": state.transfer = state.transfer === "srgb" ? "none" : "srgb"; break;
        default: return;
      }
      changed();
    });
    window.addEventListener("hashchange", () => { readFragment(); requestDraw(); });
    canvas.addEventListener("webglcontextlost", () => fail("The GPU dropped this page's WebGL context: reload the page."));
    window.addEventListener("resize", () => { resize(); requestDraw(); });
  }

  async function start() {
    if (!gl) {
      fail("This page needs WebGL2, which this browser does not offer or has turned off.");
      return;
    }
    try {
      data = parseBlob(await loadBlob());
      setUp(data);
    } catch (e) {
      fail(`bixels view: ${e.message}`);
      return;
    }
    resize();
    readFragment();
    listen();
    requestDraw();
  }
  start();
})();
