// The page's runtime indicator: what is loading, then which runtime is active,
// or that none could load (the page then keeps its baked runs).

const LOAD_STAGES = 5; // probe or download, start, NumPy, mmlab, ready

export class RuntimeStatus {
  constructor(element, runtime, { notice = null } = {}) {
    this.element = element;
    this.element.innerHTML = `<span class="label">Python</span> <span class="text">not loaded</span>
      <progress max="${LOAD_STAGES}" value="0" hidden></progress><span class="notice"></span>`;
    this.text = element.querySelector(".text");
    this.bar = element.querySelector("progress");
    if (notice) element.querySelector(".notice").textContent = " " + notice;
    this.stages = 0;
    runtime.addEventListener("progress", (event) => {
      this.stages = Math.min(this.stages + 1, LOAD_STAGES - 1);
      this.bar.hidden = false;
      this.bar.value = this.stages;
      this.text.textContent = `loading: ${event.detail.stage}…`;
      element.dataset.state = "loading";
    });
    runtime.addEventListener("state", (event) => {
      const { state, info, error } = event.detail;
      element.dataset.state = state;
      if (state === "ready") {
        this.bar.value = LOAD_STAGES;
        this.bar.hidden = true;
        element.dataset.runtime = info.runtime;
        this.text.textContent = `ready: Pyodide ${info.distribution} (${info.runtime} runtime), Python ${info.python}, NumPy ${info.numpy}`;
        this.text.title = `Pyodide reports its version as ${info.pyodide}`;
      } else if (state === "failed") {
        this.bar.hidden = true;
        this.text.textContent = `unavailable (${error.message}). The page keeps showing the baked runs.`;
      } else if (state === "idle") {
        this.stages = 0;
        this.text.textContent = "stopped; it reloads on the next run";
      } else if (state === "loading") {
        this.stages = 0;
      }
    });
  }
}
