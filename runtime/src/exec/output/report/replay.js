// The report's 3-D replay and its links to the plots: a small WebGL 1 renderer written for
// agimus (flat and Lambert shading, orbit/pan/zoom camera), the timeline, the time cursor
// shared with the SVG plots, the interactive legends, and a self-test (`#selftest` in the
// URL, or `window.agimusReport.selfTest()`). Data: the JSON of `#replay-data`, written by
// `replay.rs` (see its encoding). World frame: z up, metres, seconds.
(function () {
  "use strict";
  var errors = [];
  window.addEventListener("error", function (e) {
    errors.push(String(e.message || e));
  });

  var COLOURS = {
    robot: [0.72, 0.75, 0.8],
    object: [0.91, 0.54, 0.17],
    environment: [0.56, 0.48, 0.4],
    planned: [0.23, 0.49, 0.85]
  };

  function decode(text) {
    var bin = atob(text);
    var bytes = new Uint8Array(bin.length);
    for (var i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
    return new Int16Array(bytes.buffer, 0, bytes.length >> 1);
  }

  // ---- 4x4 matrices, column-major ----
  function identity() {
    var m = new Float32Array(16);
    m[0] = m[5] = m[10] = m[15] = 1;
    return m;
  }
  function multiply(a, b, out) {
    var r = out || new Float32Array(16);
    for (var c = 0; c < 4; c++) {
      for (var k = 0; k < 4; k++) {
        r[c * 4 + k] = a[k] * b[c * 4] + a[4 + k] * b[c * 4 + 1] +
          a[8 + k] * b[c * 4 + 2] + a[12 + k] * b[c * 4 + 3];
      }
    }
    return r;
  }
  function pose(px, py, pz, qx, qy, qz, qw, out) {
    var m = out || new Float32Array(16);
    m[0] = 1 - 2 * (qy * qy + qz * qz); m[1] = 2 * (qx * qy + qz * qw); m[2] = 2 * (qx * qz - qy * qw); m[3] = 0;
    m[4] = 2 * (qx * qy - qz * qw); m[5] = 1 - 2 * (qx * qx + qz * qz); m[6] = 2 * (qy * qz + qx * qw); m[7] = 0;
    m[8] = 2 * (qx * qz + qy * qw); m[9] = 2 * (qy * qz - qx * qw); m[10] = 1 - 2 * (qx * qx + qy * qy); m[11] = 0;
    m[12] = px; m[13] = py; m[14] = pz; m[15] = 1;
    return m;
  }
  function perspective(fovy, aspect, near, far) {
    var f = 1 / Math.tan(fovy / 2), m = new Float32Array(16);
    m[0] = f / aspect; m[5] = f;
    m[10] = (far + near) / (near - far); m[11] = -1;
    m[14] = 2 * far * near / (near - far);
    return m;
  }
  function sub(a, b) { return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]; }
  function cross(a, b) { return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]; }
  function normalise(a) {
    var l = Math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]) || 1;
    return [a[0] / l, a[1] / l, a[2] / l];
  }
  function lookAt(eye, target, up) {
    var f = normalise(sub(target, eye)), s = normalise(cross(f, up)), u = cross(s, f);
    var m = identity();
    m[0] = s[0]; m[4] = s[1]; m[8] = s[2];
    m[1] = u[0]; m[5] = u[1]; m[9] = u[2];
    m[2] = -f[0]; m[6] = -f[1]; m[10] = -f[2];
    m[12] = -(s[0] * eye[0] + s[1] * eye[1] + s[2] * eye[2]);
    m[13] = -(u[0] * eye[0] + u[1] * eye[1] + u[2] * eye[2]);
    m[14] = f[0] * eye[0] + f[1] * eye[1] + f[2] * eye[2];
    return m;
  }

  // ---- tessellation: flat arrays of (position, normal) per vertex, triangles ----
  function Builder() { this.p = []; this.n = []; }
  Builder.prototype.vertex = function (p, n) {
    this.p.push(p[0], p[1], p[2]);
    this.n.push(n[0], n[1], n[2]);
  };
  Builder.prototype.flat = function (a, b, c) {
    var n = normalise(cross(sub(b, a), sub(c, a)));
    this.vertex(a, n); this.vertex(b, n); this.vertex(c, n);
  };
  function box(b, h) {
    var s = [-1, 1];
    for (var axis = 0; axis < 3; axis++) {
      for (var si = 0; si < 2; si++) {
        var u = (axis + 1) % 3, v = (axis + 2) % 3, sign = s[si];
        var corner = function (cu, cv) {
          var p = [0, 0, 0];
          p[axis] = sign * h[axis]; p[u] = cu * h[u]; p[v] = cv * h[v];
          return p;
        };
        var a = corner(-1, -1), bb = corner(1, -1), c = corner(1, 1), d = corner(-1, 1);
        if (sign > 0) { b.flat(a, bb, c); b.flat(a, c, d); } else { b.flat(a, c, bb); b.flat(a, d, c); }
      }
    }
  }
  var SEGMENTS = 20;
  // A surface of revolution about z: profile points (radius, z, normal radial, normal z).
  function revolve(b, profile) {
    for (var i = 0; i < SEGMENTS; i++) {
      var a0 = 2 * Math.PI * i / SEGMENTS, a1 = 2 * Math.PI * (i + 1) / SEGMENTS;
      var c0 = Math.cos(a0), s0 = Math.sin(a0), c1 = Math.cos(a1), s1 = Math.sin(a1);
      for (var k = 0; k + 1 < profile.length; k++) {
        var p = profile[k], q = profile[k + 1];
        var v00 = [p[0] * c0, p[0] * s0, p[1]], n00 = [p[2] * c0, p[2] * s0, p[3]];
        var v01 = [p[0] * c1, p[0] * s1, p[1]], n01 = [p[2] * c1, p[2] * s1, p[3]];
        var v10 = [q[0] * c0, q[0] * s0, q[1]], n10 = [q[2] * c0, q[2] * s0, q[3]];
        var v11 = [q[0] * c1, q[0] * s1, q[1]], n11 = [q[2] * c1, q[2] * s1, q[3]];
        b.vertex(v00, n00); b.vertex(v01, n01); b.vertex(v11, n11);
        b.vertex(v00, n00); b.vertex(v11, n11); b.vertex(v10, n10);
      }
    }
  }
  function arc(profile, r, zc, from, to, steps) {
    for (var k = 0; k <= steps; k++) {
      var a = from + (to - from) * k / steps;
      profile.push([r * Math.cos(a), zc + r * Math.sin(a), Math.cos(a), Math.sin(a)]);
    }
  }
  function cylinder(b, r, h) {
    revolve(b, [[0, -h, 0, -1], [r, -h, 0, -1]]);
    revolve(b, [[r, -h, 1, 0], [r, h, 1, 0]]);
    revolve(b, [[r, h, 0, 1], [0, h, 0, 1]]);
  }
  function capsule(b, r, h) {
    var profile = [];
    arc(profile, r, -h, -Math.PI / 2, 0, 6);
    arc(profile, r, h, 0, Math.PI / 2, 6);
    revolve(b, profile);
  }
  function mesh(b, shape) {
    var v = decode(shape.vertices), t = decode(shape.triangles), c = shape.centre, h = shape.half;
    var at = function (i) {
      return [c[0] + h[0] * v[3 * i] / 32767, c[1] + h[1] * v[3 * i + 1] / 32767, c[2] + h[2] * v[3 * i + 2] / 32767];
    };
    for (var k = 0; k + 2 < t.length; k += 3) {
      b.flat(at(t[k] & 0xffff), at(t[k + 1] & 0xffff), at(t[k + 2] & 0xffff));
    }
  }
  function tessellate(shape) {
    var b = new Builder(), s = shape.size;
    if (shape.kind === "box") box(b, s);
    else if (shape.kind === "cylinder") cylinder(b, s[0], s[1]);
    else if (shape.kind === "sphere") capsule(b, s[0], 0);
    else if (shape.kind === "capsule") capsule(b, s[0], s[1]);
    else if (shape.kind === "mesh") mesh(b, shape);
    return b;
  }

  // ---- GL ----
  var VS = "attribute vec3 p; attribute vec3 n; uniform mat4 vp; uniform mat4 m; varying vec3 wn;" +
    "void main() { wn = mat3(m) * n; gl_Position = vp * m * vec4(p, 1.0); }";
  var FS = "precision mediump float; uniform vec3 colour; uniform float alpha; uniform float lit; varying vec3 wn;" +
    "void main() { vec3 nn = normalize(wn);" +
    " float d = max(dot(nn, normalize(vec3(0.45, 0.3, 0.85))), 0.0) + 0.35 * max(dot(nn, normalize(vec3(-0.6, -0.4, 0.2))), 0.0);" +
    " float l = mix(1.0, 0.32 + 0.68 * d, lit); gl_FragColor = vec4(colour * l, alpha); }";

  function Renderer(canvas, doc) {
    // The drawing buffer is not preserved (a copy per frame in software GL): the self-test
    // reads pixels in the task that rendered them.
    var gl = canvas.getContext("webgl", { antialias: false, preserveDrawingBuffer: false });
    if (!gl) throw new Error("WebGL is not available");
    this.gl = gl;
    var compile = function (type, src) {
      var s = gl.createShader(type);
      gl.shaderSource(s, src);
      gl.compileShader(s);
      if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(s));
      return s;
    };
    var prog = gl.createProgram();
    gl.attachShader(prog, compile(gl.VERTEX_SHADER, VS));
    gl.attachShader(prog, compile(gl.FRAGMENT_SHADER, FS));
    gl.linkProgram(prog);
    if (!gl.getProgramParameter(prog, gl.LINK_STATUS)) throw new Error(gl.getProgramInfoLog(prog));
    this.prog = prog;
    this.loc = {
      p: gl.getAttribLocation(prog, "p"), n: gl.getAttribLocation(prog, "n"),
      vp: gl.getUniformLocation(prog, "vp"), m: gl.getUniformLocation(prog, "m"),
      colour: gl.getUniformLocation(prog, "colour"), alpha: gl.getUniformLocation(prog, "alpha"),
      lit: gl.getUniformLocation(prog, "lit")
    };
    var upload = function (b) {
      var pb = gl.createBuffer();
      gl.bindBuffer(gl.ARRAY_BUFFER, pb);
      gl.bufferData(gl.ARRAY_BUFFER, new Float32Array(b.p), gl.STATIC_DRAW);
      var nb = gl.createBuffer();
      gl.bindBuffer(gl.ARRAY_BUFFER, nb);
      gl.bufferData(gl.ARRAY_BUFFER, new Float32Array(b.n), gl.STATIC_DRAW);
      return { p: pb, n: nb, count: b.p.length / 3 };
    };
    this.shapes = doc.shapes.map(function (s) {
      var x = s.x;
      return {
        link: s.link, role: s.role, mesh: upload(tessellate(s)),
        local: pose(x[0], x[1], x[2], x[3], x[4], x[5], x[6])
      };
    });
    // A 1 m grid on z = 0 around the scene.
    var g = new Builder(), o = doc.origin, half = Math.ceil(doc.range);
    for (var k = -half; k <= half; k++) {
      var x0 = Math.round(o[0]), y0 = Math.round(o[1]);
      g.vertex([x0 + k, y0 - half, 0], [0, 0, 1]); g.vertex([x0 + k, y0 + half, 0], [0, 0, 1]);
      g.vertex([x0 - half, y0 + k, 0], [0, 0, 1]); g.vertex([x0 + half, y0 + k, 0], [0, 0, 1]);
    }
    this.grid = upload(g);
    this.identity = identity();
    this.scratch = new Float32Array(16);
  }
  Renderer.prototype.bind = function (mesh) {
    var gl = this.gl;
    gl.bindBuffer(gl.ARRAY_BUFFER, mesh.p);
    gl.enableVertexAttribArray(this.loc.p);
    gl.vertexAttribPointer(this.loc.p, 3, gl.FLOAT, false, 0, 0);
    gl.bindBuffer(gl.ARRAY_BUFFER, mesh.n);
    gl.enableVertexAttribArray(this.loc.n);
    gl.vertexAttribPointer(this.loc.n, 3, gl.FLOAT, false, 0, 0);
  };
  // layers: [{links: [Float32Array(16) per link] , alpha, colour or null}]
  Renderer.prototype.draw = function (vp, layers) {
    var gl = this.gl, loc = this.loc;
    gl.viewport(0, 0, gl.drawingBufferWidth, gl.drawingBufferHeight);
    gl.clearColor(0.97, 0.97, 0.98, 1);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
    gl.enable(gl.DEPTH_TEST);
    gl.useProgram(this.prog);
    gl.uniformMatrix4fv(loc.vp, false, vp);
    gl.uniformMatrix4fv(loc.m, false, this.identity);
    gl.uniform3f(loc.colour, 0.8, 0.8, 0.82);
    gl.uniform1f(loc.alpha, 1);
    gl.uniform1f(loc.lit, 0);
    this.bind(this.grid);
    gl.drawArrays(gl.LINES, 0, this.grid.count);
    gl.uniform1f(loc.lit, 1);
    for (var li = 0; li < layers.length; li++) {
      var layer = layers[li];
      var translucent = layer.alpha < 1;
      if (translucent) {
        gl.enable(gl.BLEND);
        gl.blendFunc(gl.SRC_ALPHA, gl.ONE_MINUS_SRC_ALPHA);
        gl.depthMask(false);
      }
      gl.uniform1f(loc.alpha, layer.alpha);
      for (var i = 0; i < this.shapes.length; i++) {
        var s = this.shapes[i];
        if (s.link < 0 && translucent) continue;
        var m = s.link < 0 ? s.local : multiply(layer.links[s.link], s.local, this.scratch);
        var c = layer.colour || COLOURS[s.role] || COLOURS.environment;
        gl.uniform3f(loc.colour, c[0], c[1], c[2]);
        gl.uniformMatrix4fv(loc.m, false, m);
        this.bind(s.mesh);
        gl.drawArrays(gl.TRIANGLES, 0, s.mesh.count);
      }
      if (translucent) {
        gl.disable(gl.BLEND);
        gl.depthMask(true);
      }
    }
  };

  // ---- motions ----
  function Motion(doc, m) {
    this.t0 = m.t0;
    this.samples = m.samples;
    this.data = decode(m.data);
    this.period = doc.period;
    this.origin = doc.origin;
    this.range = doc.range;
    this.n = doc.links.length;
    this.links = [];
    for (var i = 0; i < this.n; i++) this.links.push(new Float32Array(16));
  }
  Motion.prototype.end = function () { return this.t0 + Math.max(this.samples - 1, 0) * this.period; };
  // Link placements at run time t (linear between samples, quaternions normalised).
  Motion.prototype.at = function (t) {
    if (this.samples === 0) return null;
    var u = Math.min(Math.max((t - this.t0) / this.period, 0), this.samples - 1);
    var k0 = Math.floor(u), k1 = Math.min(k0 + 1, this.samples - 1), f = u - k0;
    var d = this.data, n = this.n, o = this.origin, r = this.range / 32767;
    for (var l = 0; l < n; l++) {
      var a = (k0 * n + l) * 6, b = (k1 * n + l) * 6;
      var qa = [d[a + 3] / 32767, d[a + 4] / 32767, d[a + 5] / 32767];
      var qb = [d[b + 3] / 32767, d[b + 4] / 32767, d[b + 5] / 32767];
      var wa = Math.sqrt(Math.max(0, 1 - qa[0] * qa[0] - qa[1] * qa[1] - qa[2] * qa[2]));
      var wb = Math.sqrt(Math.max(0, 1 - qb[0] * qb[0] - qb[1] * qb[1] - qb[2] * qb[2]));
      var sgn = (qa[0] * qb[0] + qa[1] * qb[1] + qa[2] * qb[2] + wa * wb) < 0 ? -1 : 1;
      var qx = qa[0] + f * (sgn * qb[0] - qa[0]), qy = qa[1] + f * (sgn * qb[1] - qa[1]);
      var qz = qa[2] + f * (sgn * qb[2] - qa[2]), qw = wa + f * (sgn * wb - wa);
      var ql = Math.sqrt(qx * qx + qy * qy + qz * qz + qw * qw) || 1;
      pose(o[0] + r * (d[a] + f * (d[b] - d[a])), o[1] + r * (d[a + 1] + f * (d[b + 1] - d[a + 1])),
        o[2] + r * (d[a + 2] + f * (d[b + 2] - d[a + 2])), qx / ql, qy / ql, qz / ql, qw / ql, this.links[l]);
    }
    return this.links;
  };

  // ---- the page ----
  function element(tag, attrs, text) {
    var e = document.createElement(tag);
    for (var k in attrs) e.setAttribute(k, attrs[k]);
    if (text) e.textContent = text;
    return e;
  }

  function Replay(root, doc) {
    var self = this;
    this.doc = doc;
    this.canvas = root.querySelector("canvas");
    this.renderer = new Renderer(this.canvas, doc);
    this.executed = new Motion(doc, doc.executed);
    this.plans = doc.plans.filter(function (p) { return p.t0 !== null && p.samples > 0; })
      .map(function (p) { return new Motion(doc, p); });
    var end = this.executed.end();
    doc.segments.forEach(function (s) { if (isFinite(s.t1)) end = Math.max(end, s.t1); });
    this.t0 = Math.min(this.executed.samples ? this.executed.t0 : 0, 0);
    this.t1 = Math.max(end, this.t0 + 1e-3);
    this.time = this.t0;
    this.playing = false;
    this.speed = 1;
    this.lastFrame = null;
    // Camera: orbit about the centre of the shapes where the run starts.
    this.frameScene();
    // Controls.
    var bar = element("div", { "class": "replay-controls" });
    this.play = element("button", { type: "button", id: "replay-play" }, "play");
    this.slider = element("input", { type: "range", id: "replay-time", min: "0", max: "10000", value: "0", step: "1" });
    this.clock = element("span", { id: "replay-clock" });
    this.speedSelect = element("select", { id: "replay-speed" });
    [0.25, 0.5, 1, 2, 4, 8].forEach(function (v) {
      var o = element("option", { value: String(v) }, v + "×");
      if (v === 1) o.selected = true;
      self.speedSelect.appendChild(o);
    });
    this.showExecuted = element("input", { type: "checkbox", id: "replay-executed" });
    this.showExecuted.checked = true;
    this.showPlanned = element("input", { type: "checkbox", id: "replay-planned" });
    var label = function (input, text) { var l = element("label", {}); l.appendChild(input); l.appendChild(document.createTextNode(" " + text)); return l; };
    [this.play, this.slider, this.clock, document.createTextNode(" speed "), this.speedSelect,
      label(this.showExecuted, "executed"), label(this.showPlanned, "planned (blue)")].forEach(function (e) { bar.appendChild(e); });
    this.state = element("div", { "class": "replay-state", id: "replay-state" });
    root.appendChild(bar);
    root.appendChild(this.state);
    this.play.addEventListener("click", function () { self.setPlaying(!self.playing); });
    this.slider.addEventListener("input", function () {
      self.setTime(self.t0 + (self.t1 - self.t0) * self.slider.value / 10000);
    });
    this.speedSelect.addEventListener("change", function () { self.speed = Number(self.speedSelect.value); });
    this.showExecuted.addEventListener("change", function () { self.render(); });
    this.showPlanned.addEventListener("change", function () { self.render(); });
    this.mouse(this.canvas);
    this.cursors = [];
    // A plot's time cursor is a thin element over the plot in its own compositing layer
    // (will-change), so moving it does not repaint the plot's SVG.
    Array.prototype.forEach.call(document.querySelectorAll("svg.plot"), function (svg) {
      var vb = svg.viewBox.baseVal, frame = element("div", { "class": "plot-frame" });
      svg.parentNode.insertBefore(frame, svg);
      frame.appendChild(svg);
      var line = element("div", { "class": "cursor" });
      line.style.top = (100 * Number(svg.getAttribute("data-top")) / vb.height) + "%";
      line.style.height = (100 * Number(svg.getAttribute("data-height")) / vb.height) + "%";
      frame.appendChild(line);
      self.cursors.push({ svg: svg, line: line, width: vb.width });
      svg.addEventListener("click", function (e) {
        var box = svg.getBoundingClientRect(), vb = svg.viewBox.baseVal;
        var x = (e.clientX - box.left) * vb.width / box.width;
        var left = Number(svg.getAttribute("data-left")), width = Number(svg.getAttribute("data-width"));
        var x0 = Number(svg.getAttribute("data-x0")), x1 = Number(svg.getAttribute("data-x1"));
        self.setTime(x0 + (x - left) / width * (x1 - x0));
      });
    });
    this.setTime(this.t0);
  }
  Replay.prototype.frameScene = function () {
    var links = this.executed.at(this.executed.t0), lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    var p = new Float32Array(16);
    this.renderer.shapes.forEach(function (s) {
      var m = s.link < 0 ? s.local : (links ? multiply(links[s.link], s.local, p) : null);
      if (!m) return;
      for (var k = 0; k < 3; k++) { lo[k] = Math.min(lo[k], m[12 + k]); hi[k] = Math.max(hi[k], m[12 + k]); }
    });
    if (!isFinite(lo[0])) { lo = [-1, -1, 0]; hi = [1, 1, 1]; }
    this.target = [(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2];
    var extent = Math.max(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 0.3);
    this.yaw = -2.2; this.pitch = 0.4; this.distance = 0.6 + 1.9 * extent;
  };
  Replay.prototype.mouse = function (canvas) {
    var self = this, drag = null;
    canvas.addEventListener("contextmenu", function (e) { e.preventDefault(); });
    canvas.addEventListener("mousedown", function (e) {
      drag = { x: e.clientX, y: e.clientY, pan: e.button !== 0 || e.shiftKey };
      e.preventDefault();
    });
    window.addEventListener("mouseup", function () { drag = null; });
    window.addEventListener("mousemove", function (e) {
      if (!drag) return;
      var dx = e.clientX - drag.x, dy = e.clientY - drag.y;
      drag.x = e.clientX; drag.y = e.clientY;
      if (drag.pan) {
        var s = self.distance / canvas.clientHeight;
        var right = [Math.sin(self.yaw), -Math.cos(self.yaw), 0];
        var up = [-Math.sin(self.pitch) * Math.cos(self.yaw), -Math.sin(self.pitch) * Math.sin(self.yaw), Math.cos(self.pitch)];
        for (var k = 0; k < 3; k++) self.target[k] += s * (-dx * right[k] + dy * up[k]);
      } else {
        self.yaw -= dx * 0.008;
        self.pitch = Math.min(1.55, Math.max(-1.55, self.pitch + dy * 0.008));
      }
      self.render();
    });
    canvas.addEventListener("wheel", function (e) {
      self.distance = Math.min(100, Math.max(0.2, self.distance * Math.exp(e.deltaY * 0.001)));
      e.preventDefault();
      self.render();
    }, { passive: false });
  };
  Replay.prototype.setPlaying = function (on) {
    var self = this;
    if (on && this.time >= this.t1) this.time = this.t0;
    this.playing = on;
    this.play.textContent = on ? "pause" : "play";
    this.lastFrame = null;
    if (on) requestAnimationFrame(function (ts) { self.frame(ts); });
  };
  Replay.prototype.frame = function (ts) {
    var self = this;
    if (!this.playing) return;
    if (this.lastFrame !== null) {
      var t = this.time + this.speed * (ts - this.lastFrame) / 1000;
      if (t >= this.t1) { t = this.t1; this.setPlaying(false); }
      this.setTime(t);
    }
    this.lastFrame = ts;
    if (this.frameHook) this.frameHook(ts);
    if (this.playing) requestAnimationFrame(function (x) { self.frame(x); });
  };
  Replay.prototype.planAt = function (t) {
    var best = null;
    this.plans.forEach(function (p) { if (p.t0 <= t || best === null) best = p; });
    return best;
  };
  Replay.prototype.setTime = function (t) {
    this.time = Math.min(Math.max(t, this.t0), this.t1);
    var u = (this.time - this.t0) / (this.t1 - this.t0);
    this.slider.value = String(Math.round(10000 * u));
    this.clock.textContent = " t = " + this.time.toFixed(2) + " / " + this.t1.toFixed(2) + " s ";
    var seg = null, time = this.time;
    this.doc.segments.forEach(function (s) {
      if (s.t0 <= time + 1e-9 && (seg === null || s.t0 >= seg.t0)) seg = s;
    });
    this.state.textContent = seg === null ? "before execution" :
      "segment " + seg.index + " · controller " + seg.controller + " · state " + seg.from +
      (seg.to !== seg.from ? " → " + seg.to : "") + " · " + seg.status;
    // While playing, the page outside the canvas (state line, graph, plot cursors) is
    // updated at most 4 times a second: repainting large SVGs every frame costs frames.
    var now = performance.now();
    if (this.playing && this.lastDom !== undefined && now - this.lastDom < 250) {
      this.render();
      return;
    }
    this.lastDom = now;
    // The graph's current states change only with the segment.
    if (this.lastSeg !== seg) {
      this.lastSeg = seg;
      Array.prototype.forEach.call(document.querySelectorAll("[data-state]"), function (n) {
        var name = n.getAttribute("data-state");
        n.classList.toggle("current", seg !== null && (name === seg.from || name === seg.to));
      });
    }
    this.cursors.forEach(function (c) {
      var svg = c.svg, x0 = Number(svg.getAttribute("data-x0")), x1 = Number(svg.getAttribute("data-x1"));
      var x = Number(svg.getAttribute("data-left")) + (time - x0) / (x1 - x0) * Number(svg.getAttribute("data-width"));
      var inside = time >= x0 && time <= x1;
      c.line.style.left = (100 * x / c.width) + "%";
      c.line.style.visibility = inside ? "visible" : "hidden";
    });
    this.render();
  };
  Replay.prototype.render = function () {
    var c = this.canvas, w = c.clientWidth || c.width, h = c.clientHeight || c.height;
    if (c.width !== w || c.height !== h) { c.width = w; c.height = h; }
    var eye = [this.target[0] + this.distance * Math.cos(this.pitch) * Math.cos(this.yaw),
      this.target[1] + this.distance * Math.cos(this.pitch) * Math.sin(this.yaw),
      this.target[2] + this.distance * Math.sin(this.pitch)];
    var vp = multiply(perspective(0.8, w / h, 0.02, 200), lookAt(eye, this.target, [0, 0, 1]));
    var layers = [];
    if (this.showExecuted.checked) {
      var links = this.executed.at(this.time);
      if (links) layers.push({ links: links, alpha: 1, colour: null });
    }
    if (this.showPlanned.checked) {
      var plan = this.planAt(this.time);
      var planned = plan && plan.at(this.time);
      if (planned) layers.push({ links: planned, alpha: this.showExecuted.checked ? 0.4 : 1, colour: COLOURS.planned });
    }
    this.renderer.draw(vp, layers);
  };

  // ---- legends: click an entry to hide or show its series ----
  function legends() {
    Array.prototype.forEach.call(document.querySelectorAll(".legend"), function (legend) {
      var svg = document.getElementById(legend.getAttribute("data-plot"));
      Array.prototype.forEach.call(legend.querySelectorAll("[data-series]"), function (entry) {
        entry.addEventListener("click", function () {
          var off = entry.classList.toggle("off");
          Array.prototype.forEach.call(svg.querySelectorAll("path[data-series='" + entry.getAttribute("data-series") + "']"), function (p) {
            p.style.display = off ? "none" : "";
          });
        });
      });
    });
  }

  // ---- self-test ----
  function pixels(gl) {
    var w = gl.drawingBufferWidth, h = gl.drawingBufferHeight, px = new Uint8Array(4 * w * h);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
    return px;
  }
  function legendCheck() {
    var problems = [], series = 0;
    Array.prototype.forEach.call(document.querySelectorAll("svg.plot"), function (svg) {
      var legend = document.querySelector(".legend[data-plot='" + svg.id + "']");
      var drawn = {};
      Array.prototype.forEach.call(svg.querySelectorAll("path[data-series]"), function (p) {
        drawn[p.getAttribute("data-series")] = p.querySelector("title").textContent;
      });
      var listed = {};
      if (legend) {
        Array.prototype.forEach.call(legend.querySelectorAll("[data-series]"), function (e) {
          listed[e.getAttribute("data-series")] = e.textContent;
        });
      }
      Object.keys(drawn).forEach(function (k) {
        series++;
        if (listed[k] !== drawn[k]) problems.push(svg.id + ": series `" + drawn[k] + "` is not in its legend");
      });
    });
    return { series: series, problems: problems };
  }
  function selfTest(replay) {
    return new Promise(function (resolve) {
      var result = { errors: errors };
      try {
        var gl = replay.renderer.gl;
        replay.setPlaying(false);
        replay.setTime(replay.t0 + 0.2 * (replay.t1 - replay.t0));
        var a = pixels(gl);
        replay.setTime(replay.t0 + 0.8 * (replay.t1 - replay.t0));
        var b = pixels(gl);
        var bg = [a[0], a[1], a[2]], nonBackground = 0, differing = 0;
        // Background: the clear colour (0.97, 0.97, 0.98).
        bg = [247, 247, 250];
        for (var i = 0; i < a.length; i += 4) {
          if (Math.abs(a[i] - bg[0]) + Math.abs(a[i + 1] - bg[1]) + Math.abs(a[i + 2] - bg[2]) > 12) nonBackground++;
          if (Math.abs(a[i] - b[i]) + Math.abs(a[i + 1] - b[i + 1]) + Math.abs(a[i + 2] - b[i + 2]) > 12) differing++;
        }
        result.pixels = a.length / 4;
        result.nonBackground = nonBackground;
        result.differing = differing;
        result.legend = legendCheck();
      } catch (e) {
        errors.push(String(e));
      }
      // Frame rate: play for 2 s of wall time from the start, rendering every frame.
      var frames = 0, first = null, last = null, worst = 0;
      replay.setTime(replay.t0);
      replay.frameHook = function (ts) {
        if (first === null) first = ts;
        if (last !== null) worst = Math.max(worst, ts - last);
        last = ts;
        frames++;
        if (ts - first >= 2000) {
          replay.frameHook = null;
          replay.setPlaying(false);
          result.frames = frames - 1;
          result.fps = (frames - 1) / ((ts - first) / 1000);
          result.worstFrameMs = worst;
          resolve(JSON.stringify(result));
        }
      };
      replay.setPlaying(true);
    });
  }

  function start() {
    legends();
    var data = document.getElementById("replay-data");
    var root = document.getElementById("replay");
    var replay = null;
    try {
      if (data && root) replay = new Replay(root, JSON.parse(data.textContent));
    } catch (e) {
      errors.push(String(e));
      if (root) root.appendChild(element("p", { "class": "fail" }, "The 3-D replay cannot be shown: " + e));
    }
    window.agimusReport = {
      replay: replay,
      errors: errors,
      selfTest: function () { return replay ? selfTest(replay) : Promise.resolve(JSON.stringify({ errors: errors.concat(["no replay"]) })); }
    };
    if (location.hash === "#selftest") {
      window.agimusReport.selfTest().then(function (text) {
        document.body.appendChild(element("pre", { id: "selftest" }, text));
      });
    }
  }
  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", start);
  else start();
})();
