// motionvocab report player: plays the session's BVH motions (source segments, primitive
// samples, synthesised streams) as a stick figure with three.js, which the page loads as
// one classic script (window.THREE with BVHLoader and OrbitControls) so that it works
// from file://. Each motion's BVH text arrives as a script setting window.MV_BVH[key].
// State for scripts and tests: window.MV_PLAYER_STATE and #frame-counter[data-frame].
(function () {
  'use strict';
  var config = window.MV_PLAYER;
  var rootElement = document.getElementById('player');
  var status = document.getElementById('player-status');
  var state = { ready: false, loaded: 0, source: -1, frame: -1, frames: 0, error: null };
  window.MV_PLAYER_STATE = state;
  if (!config || !rootElement) return;

  function fail(message) {
    state.error = message;
    if (status) status.textContent = message;
    console.error('motionvocab player: ' + message);
  }
  if (!window.THREE || !window.THREE.BVHLoader || !window.THREE.OrbitControls) {
    fail('three.js did not load (assets/three-player.js missing?); the plots below do not need it.');
    return;
  }
  var T = window.THREE;
  var view = document.getElementById('player-view');
  var select = document.getElementById('player-source');
  var playButton = document.getElementById('player-play');
  var scrub = document.getElementById('player-scrub');
  var speedSelect = document.getElementById('player-speed');
  var counter = document.getElementById('frame-counter');
  var download = document.getElementById('player-download');

  var renderer = new T.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  view.appendChild(renderer.domElement);
  var scene = new T.Scene();
  scene.background = new T.Color(0xeef0f5);
  var camera = new T.PerspectiveCamera(40, 1, 0.01, 1e6);
  var controls = new T.OrbitControls(camera, renderer.domElement);
  controls.enableDamping = true;
  scene.add(new T.HemisphereLight(0xffffff, 0x8890a0, 2.2));
  var sun = new T.DirectionalLight(0xffffff, 1.6);
  sun.position.set(1, 2, 1.5);
  scene.add(sun);

  var boneMaterial = new T.MeshStandardMaterial({ color: 0x4e79a7, roughness: 0.55 });
  var jointMaterial = new T.MeshStandardMaterial({ color: 0xf28e2b, roughness: 0.45 });
  var cylinder = new T.CylinderGeometry(1, 1, 1, 10);
  var sphere = new T.SphereGeometry(1, 14, 10);

  var figure = null;  // {group, root, bones, links, joints, mixer, action, frameTime, frames, start, end, radius}
  var frame = 0, playing = true, speed = 1;
  var clock = new T.Clock();
  var up = new T.Vector3(0, 1, 0), a = new T.Vector3(), b = new T.Vector3(), d = new T.Vector3();

  function resize() {
    var w = view.clientWidth || 640, h = view.clientHeight || 400;
    renderer.setSize(w, h, false);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
  }
  window.addEventListener('resize', resize);
  resize();

  function loadScript(src) {
    return new Promise(function (resolve, reject) {
      var s = document.createElement('script');
      s.src = src;
      s.onload = resolve;
      s.onerror = function () { reject(new Error('cannot load ' + src)); };
      document.head.appendChild(s);
    });
  }
  function bvhText(source) {
    window.MV_BVH = window.MV_BVH || {};
    if (window.MV_BVH[source.key]) return Promise.resolve(window.MV_BVH[source.key]);
    return loadScript(source.script).then(function () {
      var text = window.MV_BVH[source.key];
      if (!text) throw new Error(source.script + ' did not define motion ' + source.key);
      return text;
    });
  }

  // World positions of every bone at the current pose.
  function updateSticks() {
    figure.root.updateMatrixWorld(true);
    for (var i = 0; i < figure.links.length; ++i) {
      var link = figure.links[i];
      link.parent.getWorldPosition(a);
      link.child.getWorldPosition(b);
      d.subVectors(b, a);
      var length = d.length();
      link.mesh.position.addVectors(a, b).multiplyScalar(0.5);
      link.mesh.scale.set(figure.radius, Math.max(length, 1e-6), figure.radius);
      if (length > 1e-9) link.mesh.quaternion.setFromUnitVectors(up, d.divideScalar(length));
    }
    for (var j = 0; j < figure.joints.length; ++j) figure.joints[j].bone.getWorldPosition(figure.joints[j].mesh.position);
  }

  function setFrame(f) {
    if (!figure) return;
    var whole = Math.min(Math.max(Math.floor(f), figure.start), figure.end - 1);
    figure.action.time = whole * figure.frameTime;
    figure.mixer.update(0);
    updateSticks();
    scrub.value = String(whole);
    counter.textContent = 'frame ' + (whole - figure.start + 1) + ' / ' + (figure.end - figure.start);
    counter.dataset.frame = String(whole);
    state.frame = whole;
  }

  // Camera and floor fitted to where the figure goes over the played range.
  function fit() {
    var box = new T.Box3();
    var steps = 12;
    for (var k = 0; k <= steps; ++k) {
      setFrame(figure.start + (figure.end - 1 - figure.start) * k / steps);
      for (var i = 0; i < figure.bones.length; ++i) box.expandByPoint(figure.bones[i].getWorldPosition(a));
    }
    var size = box.getSize(new T.Vector3());
    var centre = box.getCenter(new T.Vector3());
    // The root's path on the floor: where the figure travels (synthesised walks move).
    var path = [];
    for (var f = figure.start; f < figure.end; ++f) {
      setFrame(f);
      var p = figure.root.getWorldPosition(new T.Vector3());
      path.push(new T.Vector3(p.x, box.min.y, p.z));
    }
    if (figure.path) scene.remove(figure.path);
    figure.path = new T.Line(new T.BufferGeometry().setFromPoints(path), new T.LineBasicMaterial({ color: 0xd06030 }));
    scene.add(figure.path);
    var extent = Math.max(size.x, size.y, size.z, 1e-3);
    figure.radius = Math.max(size.y, extent * 0.4) / 70;
    if (figure.grid) scene.remove(figure.grid);
    figure.grid = new T.GridHelper(extent * 3, 24, 0xb0b4c0, 0xd4d7de);
    figure.grid.position.set(centre.x, box.min.y, centre.z);
    scene.add(figure.grid);
    controls.target.copy(centre);
    camera.position.set(centre.x + extent * 0.75, centre.y + extent * 0.3, centre.z + extent * 1.35);
    camera.near = extent / 200;
    camera.far = extent * 200;
    camera.updateProjectionMatrix();
    controls.update();
    for (var j = 0; j < figure.joints.length; ++j) figure.joints[j].mesh.scale.setScalar(figure.radius * 1.7);
  }

  function clear() {
    if (!figure) return;
    scene.remove(figure.group);
    if (figure.grid) scene.remove(figure.grid);
    if (figure.path) scene.remove(figure.path);
    figure.mixer.stopAllAction();
    figure = null;
  }

  function show(index) {
    var source = config.sources[index];
    state.ready = false;
    state.source = index;
    status.textContent = 'loading ' + source.label + '…';
    return bvhText(source).then(function (text) {
      var result = new T.BVHLoader().parse(text);
      clear();
      var group = new T.Group();
      var root = result.skeleton.bones[0];
      group.add(root);
      var bones = result.skeleton.bones, links = [], joints = [];
      for (var i = 0; i < bones.length; ++i) {
        var bone = bones[i];
        if (bone.parent && bone.parent.isBone) {
          var mesh = new T.Mesh(cylinder, boneMaterial);
          group.add(mesh);
          links.push({ parent: bone.parent, child: bone, mesh: mesh });
        }
        if (bone.name !== 'ENDSITE') {
          var ball = new T.Mesh(sphere, jointMaterial);
          group.add(ball);
          joints.push({ bone: bone, mesh: ball });
        }
      }
      scene.add(group);
      var mixer = new T.AnimationMixer(root);
      var action = mixer.clipAction(result.clip);
      action.play();
      var times = result.clip.tracks[0].times;
      var frames = times.length;
      var frameTime = frames > 1 ? times[1] - times[0] : 1 / 30;
      var start = Math.min(Math.max(source.start || 0, 0), frames - 1);
      var end = source.end < 0 ? frames : Math.min(Math.max(source.end, start + 1), frames);
      figure = { group: group, root: root, bones: bones, links: links, joints: joints, mixer: mixer, action: action,
                 frameTime: frameTime, frames: frames, start: start, end: end, radius: 1 };
      scrub.min = String(start);
      scrub.max = String(end - 1);
      fit();
      frame = start;
      setFrame(frame);
      if (source.bvh) { download.href = source.bvh; download.hidden = false; } else { download.hidden = true; }
      state.frames = end - start;
      state.loaded += 1;
      state.ready = true;
      status.textContent = source.label + ': ' + (end - start) + ' frames at ' + (1 / frameTime).toFixed(1) + ' fps';
    }).catch(function (e) { fail(e.message); });
  }

  function tick() {
    requestAnimationFrame(tick);
    var dt = Math.min(clock.getDelta(), 0.25);
    if (figure && playing) {
      frame += dt * speed / figure.frameTime;
      if (frame >= figure.end) frame = figure.start + ((frame - figure.start) % (figure.end - figure.start));
      setFrame(frame);
    }
    controls.update();
    renderer.render(scene, camera);
  }

  select.addEventListener('change', function () { show(Number(select.value)); });
  playButton.addEventListener('click', function () {
    playing = !playing;
    playButton.textContent = playing ? 'Pause' : 'Play';
  });
  scrub.addEventListener('input', function () {
    frame = Number(scrub.value);
    setFrame(frame);
  });
  speedSelect.addEventListener('change', function () { speed = Number(speedSelect.value); });
  // "play" buttons next to plots pick a motion by key.
  var buttons = document.querySelectorAll('button[data-play]');
  for (var i = 0; i < buttons.length; ++i) {
    (function (button) {
      var index = -1;
      for (var k = 0; k < config.sources.length; ++k) if (config.sources[k].key === button.dataset.play) index = k;
      if (index < 0) { button.hidden = true; return; }
      button.addEventListener('click', function () {
        select.value = String(index);
        show(index);
        document.getElementById('player-section').scrollIntoView({ behavior: 'smooth' });
      });
    })(buttons[i]);
  }
  show(Number(select.value) || 0);
  tick();
})();
