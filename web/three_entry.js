// Entry of the report's three.js bundle: three.js with BVHLoader and OrbitControls as one
// global, window.THREE, so that report pages can load it with a classic <script> from
// file:// (browsers refuse ES module imports from file:// pages).
import * as THREE from 'three';
import { BVHLoader } from 'three/examples/jsm/loaders/BVHLoader.js';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

window.THREE = Object.assign({}, THREE, { BVHLoader, OrbitControls });
