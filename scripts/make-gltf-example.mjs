#!/usr/bin/env node
// Writes scenes/showcase/gltf/portal-room.glb: a small glTF 2.0 file of the kind Blender exports,
// made here so that the repository holds the script, not only the bytes. Its nodes show what an
// imported file may hold: meshes with node transforms (a pillar turned 30 degrees), base-colour
// factors and an embedded texture (the floor), per-vertex normals (a smooth sphere), and two
// elements given by custom properties (glTF "extras", Blender's Object > Custom Properties):
// a doorway that is a portal onto a far terrace, and a box that is a compressed warped region.
// The Blender workflow is in the README ("Scenes from Blender: glTF").
//
//   node scripts/make-gltf-example.mjs [out.glb]
import { writeFileSync } from "node:fs";
import { deflateSync } from "node:zlib";

const out = process.argv[2] ?? new URL("../scenes/showcase/gltf/portal-room.glb", import.meta.url).pathname;

// ---- a checker PNG (RGB, 64x64), for the floor's base-colour texture --------------------------
function crc32(bytes) {
  let crc = ~0;
  for (const byte of bytes) {
    crc ^= byte;
    for (let k = 0; k < 8; ++k) crc = (crc >>> 1) ^ (0xedb88320 & -(crc & 1));
  }
  return ~crc >>> 0;
}
function pngChunk(type, data) {
  const chunk = Buffer.alloc(12 + data.length);
  chunk.writeUInt32BE(data.length, 0);
  chunk.write(type, 4, "latin1");
  data.copy(chunk, 8);
  chunk.writeUInt32BE(crc32(chunk.subarray(4, 8 + data.length)), 8 + data.length);
  return chunk;
}
function checkerPng(size, cells) {
  const rows = Buffer.alloc(size * (1 + 3 * size));
  for (let y = 0; y < size; ++y) {
    rows[y * (1 + 3 * size)] = 0; // filter: none
    for (let x = 0; x < size; ++x) {
      const light = (Math.floor((x * cells) / size) + Math.floor((y * cells) / size)) % 2 === 0;
      const value = light ? 230 : 90;
      rows.fill(value, y * (1 + 3 * size) + 1 + 3 * x, y * (1 + 3 * size) + 4 + 3 * x);
    }
  }
  const header = Buffer.alloc(13);
  header.writeUInt32BE(size, 0);
  header.writeUInt32BE(size, 4);
  header.set([8, 2, 0, 0, 0], 8); // 8 bits, RGB
  return Buffer.concat([
    Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]),
    pngChunk("IHDR", header),
    pngChunk("IDAT", deflateSync(rows, { level: 9 })),
    pngChunk("IEND", Buffer.alloc(0)),
  ]);
}

// ---- geometry ---------------------------------------------------------------------------------
// A box's 24 corners (4 per face, so each face has its own normal and uvs) and 12 triangles,
// counter-clockwise seen from outside.
function box([x0, y0, z0], [x1, y1, z1]) {
  const faces = [
    [[1, 0, 0], [[x1, y0, z1], [x1, y0, z0], [x1, y1, z0], [x1, y1, z1]]],
    [[-1, 0, 0], [[x0, y0, z0], [x0, y0, z1], [x0, y1, z1], [x0, y1, z0]]],
    [[0, 1, 0], [[x0, y1, z1], [x1, y1, z1], [x1, y1, z0], [x0, y1, z0]]],
    [[0, -1, 0], [[x0, y0, z0], [x1, y0, z0], [x1, y0, z1], [x0, y0, z1]]],
    [[0, 0, 1], [[x0, y0, z1], [x1, y0, z1], [x1, y1, z1], [x0, y1, z1]]],
    [[0, 0, -1], [[x1, y0, z0], [x0, y0, z0], [x0, y1, z0], [x1, y1, z0]]],
  ];
  const mesh = { positions: [], normals: [], uvs: [], indices: [] };
  for (const [normal, corners] of faces) {
    const first = mesh.positions.length / 3;
    corners.forEach((corner, i) => {
      mesh.positions.push(...corner);
      mesh.normals.push(...normal);
      mesh.uvs.push(i === 1 || i === 2 ? 1 : 0, i >= 2 ? 0 : 1);
    });
    mesh.indices.push(first, first + 1, first + 2, first, first + 2, first + 3);
  }
  return mesh;
}

// A horizontal quad at height y, facing up, its texture repeated `repeat` times across.
function floor([x0, z0], [x1, z1], y, repeat) {
  return {
    positions: [x0, y, z1, x1, y, z1, x1, y, z0, x0, y, z0],
    normals: [0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0],
    uvs: [0, repeat, repeat, repeat, repeat, 0, 0, 0],
    indices: [0, 1, 2, 0, 2, 3],
  };
}

// A vertical quad in the plane z, facing +z.
function wall([x0, y0], [x1, y1], z) {
  return { positions: [x0, y0, z, x1, y0, z, x1, y1, z, x0, y1, z], indices: [0, 1, 2, 0, 2, 3] };
}

// A UV sphere with smooth normals; its poles are rings of zero-area triangles, as modellers
// write them (the importer drops them).
function sphere(radius, rings, segments) {
  const mesh = { positions: [], normals: [], uvs: [], indices: [] };
  for (let r = 0; r <= rings; ++r) {
    const theta = (Math.PI * r) / rings;
    for (let s = 0; s <= segments; ++s) {
      const phi = (2 * Math.PI * s) / segments;
      const n = [Math.sin(theta) * Math.cos(phi), Math.cos(theta), -Math.sin(theta) * Math.sin(phi)];
      mesh.normals.push(...n);
      mesh.positions.push(...n.map((c) => radius * c));
      mesh.uvs.push(s / segments, r / rings);
    }
  }
  for (let r = 0; r < rings; ++r)
    for (let s = 0; s < segments; ++s) {
      const a = r * (segments + 1) + s, b = a + segments + 1;
      mesh.indices.push(a, b, a + 1, a + 1, b, b + 1);
    }
  return mesh;
}

// ---- the glTF document and its one binary buffer ---------------------------------------------
const gltf = {
  asset: { version: "2.0", generator: "bolyai scripts/make-gltf-example.mjs" },
  scene: 0,
  scenes: [{ nodes: [] }],
  nodes: [],
  meshes: [],
  materials: [],
  accessors: [],
  bufferViews: [],
  buffers: [],
  textures: [],
  images: [],
  samplers: [{ magFilter: 9729, minFilter: 9987, wrapS: 10497, wrapT: 10497 }],
};
const chunks = [];
let length = 0;
function view(bytes, target) {
  const padded = Buffer.concat([bytes, Buffer.alloc((4 - (bytes.length % 4)) % 4)]);
  gltf.bufferViews.push({ buffer: 0, byteOffset: length, byteLength: bytes.length, ...(target ? { target } : {}) });
  chunks.push(padded);
  length += padded.length;
  return gltf.bufferViews.length - 1;
}
function accessor(values, type, componentType, target) {
  const array = componentType === 5126 ? new Float32Array(values) : new Uint32Array(values);
  const components = { SCALAR: 1, VEC2: 2, VEC3: 3 }[type];
  const entry = { bufferView: view(Buffer.from(array.buffer), target), componentType, count: values.length / components, type };
  if (type === "VEC3" && componentType === 5126) {
    entry.min = [0, 1, 2].map((c) => Math.min(...values.filter((_, i) => i % 3 === c)));
    entry.max = [0, 1, 2].map((c) => Math.max(...values.filter((_, i) => i % 3 === c)));
  }
  gltf.accessors.push(entry);
  return gltf.accessors.length - 1;
}
function material(name, baseColorFactor, roughnessFactor, texture) {
  gltf.materials.push({
    name,
    pbrMetallicRoughness: {
      baseColorFactor,
      metallicFactor: 0,
      roughnessFactor,
      ...(texture !== undefined ? { baseColorTexture: { index: texture } } : {}),
    },
  });
  return gltf.materials.length - 1;
}
function node(name, mesh, materialIndex, extra = {}) {
  const attributes = { POSITION: accessor(mesh.positions, "VEC3", 5126, 34962) };
  if (mesh.normals) attributes.NORMAL = accessor(mesh.normals, "VEC3", 5126, 34962);
  if (mesh.uvs) attributes.TEXCOORD_0 = accessor(mesh.uvs, "VEC2", 5126, 34962);
  const primitive = { attributes, indices: accessor(mesh.indices, "SCALAR", 5125, 34963) };
  if (materialIndex !== undefined) primitive.material = materialIndex;
  gltf.meshes.push({ name, primitives: [primitive] });
  gltf.nodes.push({ name, mesh: gltf.meshes.length - 1, ...extra });
  gltf.scenes[0].nodes.push(gltf.nodes.length - 1);
}

gltf.images.push({ name: "checker", mimeType: "image/png", bufferView: view(checkerPng(64, 8)) });
gltf.textures.push({ sampler: 0, source: 0 });
const stone = material("Stone", [0.9, 0.85, 0.75, 1], 0.8, 0);
const moss = material("Moss", [0.35, 0.6, 0.3, 1], 0.9, 0);
const brick = material("Brick", [0.7, 0.25, 0.2, 1], 0.6);
const gold = material("Gold", [0.95, 0.75, 0.3, 1], 0.3);

node("Floor", floor([-800, -1400], [800, 400], -200, 8), stone);
// The doorway's wall: two piers and a lintel around the portal, x[-100, 100] y[-200, 100].
node("Wall left", box([-500, -200, -420], [-100, 200, -400]), brick);
node("Wall right", box([100, -200, -420], [500, 200, -400]), brick);
node("Lintel", box([-100, 100, -420], [100, 200, -400]), brick);
// A pillar, modelled at the origin and placed by its node: turned 30 degrees about y.
node("Pillar", box([-50, -200, -50], [50, 150, 50]), brick, {
  translation: [-450, 0, -900],
  rotation: [0, Math.sin(Math.PI / 12), 0, Math.cos(Math.PI / 12)],
});
// Through the doorway: a mossy terrace 5000 units east, with a golden sphere on it.
node("Terrace", floor([4200, -2400], [5800, -800], -200, 8), moss);
node("Sphere", sphere(120, 24, 48), gold, { translation: [5000, -80, -1600] });
// The portal: its mesh fills the doorway; what it does is in its custom properties, Blender's
// flat names with dots standing for nesting.
node("Doorway", wall([-100, -200], [100, 100], -400), undefined, {
  extras: { bolyai: "portal", "transform.translation": [5000, 0, -800], two_way: true },
});
// A compressed tunnel beside the door, seen through or walked along -z: everything beyond it
// comes closer.
node("Squeeze", box([200, -205, -1300], [600, 205, -700]), undefined, {
  extras: { bolyai: "region", kind: "warped", axis: [0, 0, -1], mode: "compressed", intensity: 2 },
});

const bin = Buffer.concat(chunks);
gltf.buffers.push({ byteLength: bin.length });
const json = Buffer.from(JSON.stringify(gltf), "utf8");
const jsonChunk = Buffer.concat([json, Buffer.alloc((4 - (json.length % 4)) % 4, 0x20)]);
const header = Buffer.alloc(12);
header.writeUInt32LE(0x46546c67, 0); // "glTF"
header.writeUInt32LE(2, 4);
header.writeUInt32LE(12 + 8 + jsonChunk.length + 8 + bin.length, 8);
const chunkHeader = (size, type) => {
  const h = Buffer.alloc(8);
  h.writeUInt32LE(size, 0);
  h.writeUInt32LE(type, 4);
  return h;
};
writeFileSync(
  out,
  Buffer.concat([header, chunkHeader(jsonChunk.length, 0x4e4f534a), jsonChunk, chunkHeader(bin.length, 0x004e4942), bin]),
);
console.log(out);
