// The ES module of `sdfc compile --module`, imported by node (a JavaScript engine outside any
// browser: the module must need nothing but itself), and its tablesTexture helper called with a
// recording WebGL2 context and a recording three.js namespace. tests/cli_test.cpp runs it as
//   node module_in_node.mjs MODULE_FILE [tables|no-tables]
// and reads its exit status (0: every check held) and its messages. The WebGL2 path is also drawn
// for real in Chromium (tests/web/check_web.py); three.js is not drawn because Debian 12's
// libjs-three (r111) predates RawShaderMaterial's GLSL3 (r118), so its calls are checked here
// against three.js's documented DataTexture: new DataTexture(data, width, height, format, type).
import { pathToFileURL } from "node:url";

const [file, expect] = process.argv.slice(2);
const m = await import(pathToFileURL(file).href);
let failures = 0;
function check(ok, what) {
  if (!ok) {
    console.log("FAILED: " + what);
    failures += 1;
  }
}

for (const name of ["glslVersion", "vertexShader", "fragmentShader", "uniformList", "lipschitz", "bounds", "uniforms",
                    "animatedValue", "tablesTexture"])
  check(name in m, "the module exports " + name);
check(m.glslVersion === "300 es", "glslVersion is \"300 es\"");
check(!m.fragmentShader.startsWith("#version") && m.fragmentShader.includes("void main()"), "fragmentShader without #version");

const entry = m.uniformList.find(u => u.role === "tables");
check((entry !== undefined) === (expect === "tables"), "the scene " + (expect === "tables" ? "has" : "has no") + " tables entry");
if (!entry) {
  check(m.tablesTexture({}) === null, "tablesTexture is null without tables");
} else {
  // The shader reads texels row by row from (0, 0), 4 floats each, width x height of them.
  check(entry.texels.length === 4 * entry.width * entry.height, "texels fill width x height RGBA texels");

  // WebGL2: constants as WebGL2RenderingContext numbers them; every call recorded.
  const calls = [];
  const gl = {
    TEXTURE_2D: 0x0de1, TEXTURE_MIN_FILTER: 0x2801, TEXTURE_MAG_FILTER: 0x2800, NEAREST: 0x2600, RGBA32F: 0x8814,
    RGBA: 0x1908, FLOAT: 0x1406, UNPACK_FLIP_Y_WEBGL: 0x9240,
    flip: true,  // a host that flips its image uploads: the tables must not be flipped
    createTexture() { return { texture: true }; },
    bindTexture(...a) { calls.push(["bindTexture", ...a]); },
    texParameteri(...a) { calls.push(["texParameteri", ...a]); },
    getParameter(p) { return p === this.UNPACK_FLIP_Y_WEBGL ? this.flip : undefined; },
    pixelStorei(p, v) { if (p === this.UNPACK_FLIP_Y_WEBGL) this.flip = v; calls.push(["pixelStorei", p, v]); },
    texImage2D(...a) { calls.push(["texImage2D", ...a, this.flip]); },
  };
  const texture = m.tablesTexture(gl);
  check(texture && texture.texture, "tablesTexture(gl) returns the texture it created");
  const has = (...want) => calls.some(c => want.every((w, i) => c[i] === w));
  check(has("bindTexture", gl.TEXTURE_2D, texture), "the texture is bound to TEXTURE_2D");
  check(has("texParameteri", gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST), "minification filter NEAREST");
  check(has("texParameteri", gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST), "magnification filter NEAREST");
  const upload = calls.find(c => c[0] === "texImage2D");
  check(upload !== undefined, "texImage2D is called");
  if (upload) {
    const [, target, level, internal, width, height, border, format, type, data, flipped] = upload;
    check(target === gl.TEXTURE_2D && level === 0 && border === 0, "level 0 of TEXTURE_2D");
    check(internal === gl.RGBA32F && format === gl.RGBA && type === gl.FLOAT, "RGBA32F from RGBA floats");
    check(width === entry.width && height === entry.height, "the entry's width x height");
    check(data instanceof Float32Array && data.length === entry.texels.length &&
          data.every((v, i) => v === Math.fround(entry.texels[i])), "the entry's texels as 32-bit floats");
    check(flipped === false, "uploaded unflipped");
  }
  check(gl.flip === true, "the host's UNPACK_FLIP_Y_WEBGL is put back");

  // three.js: a DataTexture that keeps its constructor's arguments, filters as three.js defaults them.
  class DataTexture {
    constructor(data, width, height, format, type) {
      Object.assign(this, { image: { data, width, height }, format, type, minFilter: "LinearMipmapLinear", magFilter: "Linear",
                            generateMipmaps: true, flipY: true, needsUpdate: false });
    }
  }
  const THREE = { DataTexture, RGBAFormat: 1023, FloatType: 1015, NearestFilter: 1003 };
  const t = m.tablesTexture(THREE);
  check(t instanceof DataTexture, "tablesTexture(THREE) returns a THREE.DataTexture");
  if (t instanceof DataTexture) {
    check(t.image.width === entry.width && t.image.height === entry.height, "three.js: the entry's width x height");
    check(t.image.data instanceof Float32Array && t.image.data.length === entry.texels.length &&
          t.image.data.every((v, i) => v === Math.fround(entry.texels[i])), "three.js: the entry's texels");
    check(t.format === THREE.RGBAFormat && t.type === THREE.FloatType, "three.js: RGBAFormat, FloatType");
    check(t.internalFormat === "RGBA32F", "three.js: internalFormat RGBA32F");
    check(t.minFilter === THREE.NearestFilter && t.magFilter === THREE.NearestFilter, "three.js: nearest filtering");
    check(t.generateMipmaps === false && t.flipY === false && t.needsUpdate === true, "three.js: one level, unflipped, uploaded");
  }
}
console.log(failures ? failures + " checks failed" : "module checks passed");
process.exit(failures ? 1 : 0);
