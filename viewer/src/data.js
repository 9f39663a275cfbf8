// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Decoding of the scene's binary arrays: the C++ side writes float32 / uint32 arrays as
// base64 strings (little-endian), which keeps a 1000-frame clip a few MB inside the page.

export function base64Bytes(text) {
  const bin = atob(text);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
  return bytes;
}

export function float32s(text) {
  const b = base64Bytes(text);
  return new Float32Array(b.buffer, b.byteOffset, b.byteLength / 4);
}

export function uint32s(text) {
  const b = base64Bytes(text);
  return new Uint32Array(b.buffer, b.byteOffset, b.byteLength / 4);
}
