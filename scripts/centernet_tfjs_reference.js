// The TF.js reference run of the packaged CenterNet, as @vladmandic/human runs it (centernet.ts): the RGB
// image (0-255 floats) resized bilinearly into 512x512, 'tower_0/detections' executed, then NMS. Two changes,
// both as the model's training repository does at inference with OpenCV: the image is letterboxed (scaled to
// fit, aspect kept, centred on black) where Human stretches it, with half-pixel centres; boxes are mapped
// back through the same letterbox.
// Usage: node centernet_tfjs_reference.js MODEL_DIR IMAGE.rgb WIDTH HEIGHT [MIN_SCORE] [IOU] [DROP]
// DROP: comma-separated class ids removed before NMS (SeeAsk never reports COCO's scenery, such as the
// dining table, so a table's box must not suppress the cup on it).
// IMAGE.rgb holds HEIGHT*WIDTH*3 raw bytes. Prints JSON [{box: [x0,y0,x1,y1] (pixels), score, class}].
const fs = require('fs');
const path = require('path');
const tf = require('@tensorflow/tfjs');
const wasm = require('@tensorflow/tfjs-backend-wasm');

async function main() {
  const [modelDir, imagePath, w, h, minScore = '0.2', iou = '0.4', drop = ''] = process.argv.slice(2);
  const dropped = new Set(drop.split(',').filter((c) => c !== '').map(Number));
  const width = Number(w);
  const height = Number(h);
  const wasmDir = path.dirname(require.resolve('@tensorflow/tfjs-backend-wasm/dist/tfjs-backend-wasm.wasm'));
  wasm.setWasmPaths(wasmDir + path.sep);
  await tf.setBackend('wasm');
  const json = JSON.parse(fs.readFileSync(path.join(modelDir, 'centernet.json')));
  const weights = fs.readFileSync(path.join(modelDir, 'centernet.bin'));
  const model = await tf.loadGraphModel(tf.io.fromMemory({
    modelTopology: json.modelTopology,
    weightSpecs: json.weightsManifest[0].weights,
    weightData: weights.buffer.slice(weights.byteOffset, weights.byteOffset + weights.byteLength),
  }));
  const size = model.inputs[0].shape[2];
  const pixels = tf.tensor(new Uint8Array(fs.readFileSync(imagePath)), [1, height, width, 3], 'int32');
  const scale = size / Math.max(width, height);
  const [fitW, fitH] = [Math.min(size, Math.max(1, Math.round(width * scale))),
    Math.min(size, Math.max(1, Math.round(height * scale)))];
  const [dx, dy] = [Math.floor((size - fitW) / 2), Math.floor((size - fitH) / 2)];
  const fitted = tf.image.resizeBilinear(tf.cast(pixels, 'float32'), [fitH, fitW], false, true);
  const resized = tf.pad(fitted, [[0, 0], [dy, size - fitH - dy], [dx, size - fitW - dx], [0, 0]]);
  const res = model.execute(resized, ['tower_0/detections']);
  const detections = (await res.array())[0].filter((d) => !dropped.has(d[5]));
  const boxes = tf.tensor(detections.map((d) => [d[1], d[0], d[3], d[2]]));
  const scores = tf.tensor(detections.map((d) => d[4]));
  const keep = await (await tf.image.nonMaxSuppressionAsync(boxes, scores, 100, Number(iou), Number(minScore))).data();
  const out = Array.from(keep).map((i) => ({
    box: [(detections[i][0] - dx) / scale, (detections[i][1] - dy) / scale,
      (detections[i][2] - dx) / scale, (detections[i][3] - dy) / scale],
    score: detections[i][4],
    class: detections[i][5],
  }));
  process.stdout.write(JSON.stringify(out));
}

main().catch((err) => { console.error(String(err)); process.exit(1); });
