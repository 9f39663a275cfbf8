// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The timeline of a motion: play/pause, a scrub slider and the frame/time readout. It owns the
// current frame and calls onFrame(t) whenever it changes (slider input, playback).

export class Timeline {
  constructor(parent, numFrames, frameTime, onFrame) {
    this.numFrames = numFrames;
    this.frameTime = frameTime > 0 ? frameTime : 1 / 30;
    this.onFrame = onFrame;
    this.frame = 0;
    this.playing = false;
    this.root = document.createElement('div');
    this.root.id = 'timeline';
    this.button = document.createElement('button');
    this.button.id = 'play';
    this.button.textContent = 'play';
    this.slider = document.createElement('input');
    this.slider.id = 'scrub';
    this.slider.type = 'range';
    this.slider.min = '0';
    this.slider.max = String(numFrames - 1);
    this.slider.step = '1';
    this.slider.value = '0';
    this.label = document.createElement('span');
    this.label.id = 'frame-label';
    this.root.append(this.button, this.slider, this.label);
    parent.append(this.root);
    this.button.addEventListener('click', () => this.setPlaying(!this.playing));
    this.slider.addEventListener('input', () => {
      this.setPlaying(false);
      this.setFrame(Number(this.slider.value));
    });
    this.updateLabel();
  }

  setPlaying(on) {
    this.playing = on;
    this.button.textContent = on ? 'pause' : 'play';
    this.startWall = performance.now();
    this.startFrame = this.frame;
  }

  /// Advances playback (called once per animation frame).
  tick(now) {
    if (!this.playing) return;
    const t = this.startFrame + Math.floor((now - this.startWall) / 1000 / this.frameTime);
    this.setFrame(t % this.numFrames);
  }

  setFrame(t) {
    const f = Math.max(0, Math.min(this.numFrames - 1, Math.round(t)));
    if (f === this.frame && this.slider.value === String(f)) return;
    this.frame = f;
    this.slider.value = String(f);
    this.updateLabel();
    this.onFrame(f);
  }

  updateLabel() {
    this.label.textContent = `frame ${this.frame} / ${this.numFrames - 1}  ` +
      `t = ${(this.frame * this.frameTime).toFixed(3)} s`;
  }
}
