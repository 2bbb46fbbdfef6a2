// Play/pause, a scrubber and a speed choice for a recorded run (over time, or over the
// parameter of a motion).  It only moves through the recorded frame values and tells
// listeners which frame to show.

const SPEEDS = [0.5, 1, 2, 4];

export class Playback {
  constructor(container, { onFrame, speed = 2, label = "t", unit = "s" }) {
    this.onFrame = onFrame;
    this.label = label;
    this.unit = unit;
    this.times = [0];
    this.index = 0;
    this.playing = false;
    this.speed = speed;
    this.root = document.createElement("div");
    this.root.className = "playback";
    this.root.innerHTML = `
      <button type="button" class="play" aria-label="Play">Play</button>
      <input type="range" class="scrubber" min="0" max="0" step="1" value="0" aria-label="Time">
      <output class="time"></output>
      <label class="speed">speed <select>${SPEEDS.map((s) => `<option value="${s}"${s === speed ? " selected" : ""}>${s}x</option>`).join("")}</select></label>`;
    container.appendChild(this.root);
    this.button = this.root.querySelector(".play");
    this.scrubber = this.root.querySelector(".scrubber");
    this.timeLabel = this.root.querySelector(".time");
    this.button.addEventListener("click", () => (this.playing ? this.pause() : this.play()));
    this.scrubber.addEventListener("input", () => {
      this.pause();
      this.seek(Number(this.scrubber.value));
    });
    this.root.querySelector("select").addEventListener("change", (event) => {
      this.speed = Number(event.target.value);
    });
  }

  /** Load new frame times (s); keeps the current time when it is still inside the run. */
  load(times) {
    const current = this.times[this.index] || 0;
    this.times = times;
    this.scrubber.max = String(Math.max(times.length - 1, 0));
    let k = times.findIndex((t) => t >= current);
    if (k < 0) k = times.length - 1;
    this.seek(k);
  }

  seek(index) {
    this.index = Math.max(0, Math.min(index, this.times.length - 1));
    this.scrubber.value = String(this.index);
    this.timeLabel.textContent = `${this.label} = ${this.times[this.index].toFixed(2)} ${this.unit}`;
    this.onFrame(this.index, this.times[this.index]);
  }

  play() {
    if (this.index >= this.times.length - 1) this.seek(0);
    this.playing = true;
    this.button.textContent = "Pause";
    this.button.setAttribute("aria-label", "Pause");
    let last = performance.now();
    let clock = this.times[this.index];
    const tick = (now) => {
      if (!this.playing) return;
      clock += ((now - last) / 1000) * this.speed;
      last = now;
      let k = this.index;
      while (k < this.times.length - 1 && this.times[k + 1] <= clock) k++;
      if (k !== this.index) this.seek(k);
      if (this.index >= this.times.length - 1) this.pause();
      else requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  }

  pause() {
    this.playing = false;
    this.button.textContent = "Play";
    this.button.setAttribute("aria-label", "Play");
  }
}
