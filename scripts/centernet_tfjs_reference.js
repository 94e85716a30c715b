// The TF.js reference run of the packaged CenterNet, as @vladmandic/human runs it (centernet.ts):
// resize the RGB image (0-255 floats) bilinearly to 512x512, execute 'tower_0/detections', then NMS.
// Usage: node centernet_tfjs_reference.js MODEL_DIR IMAGE.rgb WIDTH HEIGHT [MIN_SCORE] [IOU]
// IMAGE.rgb holds HEIGHT*WIDTH*3 raw bytes. Prints JSON [{box: [x0,y0,x1,y1] (pixels), score, class}].
const fs = require('fs');
const path = require('path');
const tf = require('@tensorflow/tfjs');
const wasm = require('@tensorflow/tfjs-backend-wasm');

async function main() {
  const [modelDir, imagePath, w, h, minScore = '0.2', iou = '0.4'] = process.argv.slice(2);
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
  const resized = tf.image.resizeBilinear(tf.cast(pixels, 'float32'), [size, size]);
  const res = model.execute(resized, ['tower_0/detections']);
  const detections = (await res.array())[0];
  const boxes = tf.tensor(detections.map((d) => [d[1], d[0], d[3], d[2]]));
  const scores = tf.tensor(detections.map((d) => d[4]));
  const keep = await (await tf.image.nonMaxSuppressionAsync(boxes, scores, 100, Number(iou), Number(minScore))).data();
  const out = Array.from(keep).map((i) => ({
    box: [detections[i][0] / size * width, detections[i][1] / size * height,
      detections[i][2] / size * width, detections[i][3] / size * height],
    score: detections[i][4],
    class: detections[i][5],
  }));
  process.stdout.write(JSON.stringify(out));
}

main().catch((err) => { console.error(String(err)); process.exit(1); });
