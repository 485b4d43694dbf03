#include "render/viewer.h"

#include <cstdlib>
#include <filesystem>

#ifndef HOLISTIC_DEFAULT_WEB_DIR
#define HOLISTIC_DEFAULT_WEB_DIR ""
#endif

namespace holistic::render {
namespace {

std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

constexpr const char* kHead = R"HTML(<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>@TITLE@ - holistic viewer</title>
<style>
  html, body { margin: 0; height: 100%; overflow: hidden; background: #ecebe8;
               font: 13px/1.4 system-ui, sans-serif; color: #333; }
  #view { position: absolute; inset: 0; }
  #panel { position: absolute; top: 10px; left: 10px; z-index: 2; max-width: 360px;
           background: rgba(255,255,255,.92); padding: 8px 12px; border-radius: 6px;
           box-shadow: 0 1px 4px rgba(0,0,0,.25); }
  #panel h1 { font-size: 14px; margin: 0 0 4px; }
  #status.error { color: #b00020; font-weight: 600; }
  #toggles label { margin-right: 10px; user-select: none; }
  .help { color: #777; font-size: 12px; margin-top: 4px; }
  .label { font-size: 11px; padding: 1px 5px; border-radius: 3px; white-space: nowrap;
           background: rgba(255,255,255,.88); color: #222; border-left: 4px solid #888;
           box-shadow: 0 1px 2px rgba(0,0,0,.25); }
</style>
</head>
<body data-loaded="false">
<div id="view"></div>
<div id="panel">
  <h1>@TITLE@</h1>
  <div id="status">loading the scene...</div>
  <div id="toggles">
    <label><input type="checkbox" id="t-labels" checked> labels</label>
    <label><input type="checkbox" id="t-layout" checked> room</label>
    <label id="l-truth" hidden><input type="checkbox" id="t-truth" checked> truth</label>
  </div>
  <div class="help">drag: orbit &middot; right-drag: pan &middot; wheel: zoom &middot;
    C: the photo's camera &middot; R: overview</div>
</div>
<script src="holistic-three.js"></script>
<script id="scene-glb" type="application/octet-stream">
)HTML";

// The viewer itself. Classic script on purpose: see viewer.h.
constexpr const char* kScript = R"JS(
</script>
<script>
(function () {
  'use strict';
  var statusEl = document.getElementById('status');
  function fail(message) {
    statusEl.textContent = message;
    statusEl.className = 'error';
    document.body.dataset.loaded = 'error';
    document.title = '[error] ' + document.title;
  }
  var H = window.HolisticThree;
  if (!H) {
    fail('holistic-three.js was not found next to this page: run scripts/install-web-deps, ' +
         'then holistic render again.');
    return;
  }
  var THREE = H.THREE;
  var renderer;
  try {
    renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  } catch (e) {
    fail('WebGL is not available in this browser: ' + e.message);
    return;
  }
  var view = document.getElementById('view');
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setSize(window.innerWidth, window.innerHeight);
  view.appendChild(renderer.domElement);
  var labels = new H.CSS2DRenderer();
  labels.setSize(window.innerWidth, window.innerHeight);
  labels.domElement.style.position = 'absolute';
  labels.domElement.style.top = '0';
  labels.domElement.style.pointerEvents = 'none';
  view.appendChild(labels.domElement);

  var scene = new THREE.Scene();
  scene.background = new THREE.Color(0xecebe8);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x8a8a80, 2.2));
  var sun = new THREE.DirectionalLight(0xffffff, 1.6);
  sun.position.set(3, 8, 5);
  scene.add(sun);
  var camera = new THREE.PerspectiveCamera(50, window.innerWidth / window.innerHeight, 0.02, 500);
  var controls = new H.OrbitControls(camera, renderer.domElement);
  function draw() {
    renderer.render(scene, camera);
    labels.render(scene, camera);
  }
  controls.addEventListener('change', draw);
  window.addEventListener('resize', function () {
    camera.aspect = window.innerWidth / window.innerHeight;
    camera.updateProjectionMatrix();
    renderer.setSize(window.innerWidth, window.innerHeight);
    labels.setSize(window.innerWidth, window.innerHeight);
    draw();
  });

  var text = document.getElementById('scene-glb').textContent.replace(/\s+/g, '');
  var raw = atob(text), bytes = new Uint8Array(raw.length);
  for (var i = 0; i < raw.length; ++i) bytes[i] = raw.charCodeAt(i);

  new H.GLTFLoader().parse(bytes.buffer, '', function (gltf) {
    var root = gltf.scene;
    scene.add(root);
    root.updateMatrixWorld(true);
    var layout = [], truth = [], tags = [], photo = null, counts = { object: 0, person: 0 };
    root.traverse(function (o) {
      var u = o.userData || {};
      if (u.kind === 'layout') layout.push(o);
      if (u.kind === 'truth' && o.name === 'truth') truth.push(o);
      if (u.kind === 'camera') photo = o;
      if (u.kind === 'object' || u.kind === 'person') counts[u.kind]++;
    });
    // A label above each object and person, edged in its colour.
    root.traverse(function (o) {
      var u = o.userData || {};
      if ((u.kind !== 'object' && u.kind !== 'person') || !u.label) return;
      var box = new THREE.Box3().setFromObject(o);
      var div = document.createElement('div');
      div.className = 'label';
      div.textContent = u.label;
      var colour = null;
      o.traverse(function (m) {
        if (!colour && m.isMesh && m.material && m.material.color) colour = m.material.color;
      });
      if (colour) div.style.borderLeftColor = colour.getStyle();
      var tag = new H.CSS2DObject(div);
      tag.position.set((box.min.x + box.max.x) / 2, box.max.y + 0.06, (box.min.z + box.max.z) / 2);
      scene.add(tag);
      tags.push(tag);
    });

    var box = new THREE.Box3().setFromObject(root);
    // Frame what the scene is about (objects and people), not the whole room.
    var content = new THREE.Box3();
    root.traverse(function (o) {
      var k = (o.userData || {}).kind;
      if (k === 'object' || k === 'person') content.union(new THREE.Box3().setFromObject(o));
    });
    if (content.isEmpty()) content.copy(box);
    var size = box.getSize(new THREE.Vector3()), centre = content.getCenter(new THREE.Vector3());
    var csize = content.getSize(new THREE.Vector3());
    var reach = Math.max(size.x, size.y, size.z, 1);
    var cells = Math.ceil(Math.max(size.x, size.z)) + 2;
    if (cells % 2) cells += 1;
    // Metre grid on the floor, on whole metres of the scene's frame.
    var grid = new THREE.GridHelper(cells, cells, 0x8a8a82, 0xaaaaa2);
    var mid = box.getCenter(new THREE.Vector3());
    grid.position.set(Math.round(mid.x), box.min.y + 0.005, Math.round(mid.z));
    scene.add(grid);
    camera.near = reach / 500;
    camera.far = reach * 50;

    function overview() {
      // Behind and above the photo's camera (glTF +z is behind it), looking at the content.
      var d = Math.max(3, 1.9 * Math.max(csize.x, csize.z, csize.y));
      var dir = new THREE.Vector3(0.3, 0.8, 1.0).normalize();
      camera.fov = 45;
      camera.position.copy(centre).addScaledVector(dir, d);
      controls.target.copy(centre);
      camera.updateProjectionMatrix();
      controls.update();
      draw();
    }
    function fromPhoto() {
      if (!photo) return;
      var p = new THREE.Vector3(), q = new THREE.Quaternion();
      photo.getWorldPosition(p);
      photo.getWorldQuaternion(q);
      if (gltf.cameras.length) camera.fov = gltf.cameras[0].fov;
      camera.position.copy(p);
      controls.target.copy(new THREE.Vector3(0, 0, -2).applyQuaternion(q).add(p));
      camera.updateProjectionMatrix();
      controls.update();
      draw();
    }
    function bind(id, list) {
      var el = document.getElementById(id);
      el.addEventListener('change', function () {
        list.forEach(function (o) { o.visible = el.checked; });
        draw();
      });
    }
    bind('t-labels', tags);
    bind('t-layout', layout);
    if (truth.length) {
      document.getElementById('l-truth').hidden = false;
      bind('t-truth', truth);
    }
    window.addEventListener('keydown', function (e) {
      if (e.key === 'c' || e.key === 'C') fromPhoto();
      if (e.key === 'r' || e.key === 'R') overview();
    });
    statusEl.textContent = counts.object + ' objects, ' + counts.person + ' people' +
        (truth.length ? ', with ground truth' : '') + '. Metres, grid 1 m.';
    overview();
    window.holisticViewer = { scene: scene, camera: camera, controls: controls, draw: draw };
    requestAnimationFrame(function () {
      draw();
      document.body.dataset.loaded = 'true';
      document.title = '[loaded] ' + document.title;
    });
  }, function (e) {
    fail('cannot read the embedded scene: ' + (e && e.message ? e.message : e));
  });
})();
</script>
</body>
</html>
)JS";

void replace_all(std::string* s, const std::string& from, const std::string& to) {
  for (size_t at = s->find(from); at != std::string::npos; at = s->find(from, at + to.size())) s->replace(at, from.size(), to);
}

}  // namespace

std::string base64(const std::string& bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string viewer_html(const std::string& glb_bytes, const std::string& title) {
  std::string head = kHead;
  replace_all(&head, "@TITLE@", html_escape(title));
  // Lines of 76 characters keep the page friendly to editors and diff tools.
  const std::string b64 = base64(glb_bytes);
  std::string body;
  body.reserve(b64.size() + b64.size() / 76 + 1);
  for (size_t i = 0; i < b64.size(); i += 76) body += b64.substr(i, 76) + "\n";
  return head + body + kScript;
}

std::string find_three_bundle() {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (const char* env = std::getenv("HOLISTIC_WEB_DIR"); env && *env) {
    const fs::path p = fs::path(env) / "dist" / kThreeBundleName;
    return fs::is_regular_file(p, ec) ? p.string() : std::string();
  }
  const fs::path p = fs::path(HOLISTIC_DEFAULT_WEB_DIR) / "dist" / kThreeBundleName;
  return std::string(HOLISTIC_DEFAULT_WEB_DIR).empty() || !fs::is_regular_file(p, ec) ? std::string() : p.string();
}

}  // namespace holistic::render
