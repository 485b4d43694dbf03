// The one script viewer.html loads: three.js and the three add-ons the viewer uses, bundled
// by `npm run build` (scripts/install-web-deps) into dist/holistic-three.js as a classic
// script, because pages opened from file:// cannot import ES modules.
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { CSS2DRenderer, CSS2DObject } from 'three/addons/renderers/CSS2DRenderer.js';

window.HolisticThree = { THREE, GLTFLoader, OrbitControls, CSS2DRenderer, CSS2DObject };
