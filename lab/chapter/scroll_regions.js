// Display equations wider than their column scroll sideways inside their own box (.math-display, overflow-x: auto in
// lab.css); a keyboard reaches the hidden part only if it can focus the box.  While a box overflows it is in the Tab
// order (tabindex 0), and marked data-keys so that the chapter's step navigation (steps.js) leaves its arrow keys to
// it; once it fits again (a wider window, a step hidden) it leaves the Tab order, so an equation that fits costs a
// keyboard user no stop.  Boxes are watched with a ResizeObserver: a step shown, a window resized.

const SLACK_PX = 1; // scrollWidth and clientWidth are rounded: a box 1 px over is not one that scrolls

/** Whether `box` scrolls sideways now (its content wider than its inner width). */
export function scrollsSideways(box) {
  return box.scrollWidth > box.clientWidth + SLACK_PX;
}

/** Keep every `selector` box under `root` focusable exactly while it scrolls sideways; returns the observer. */
export function focusableWhileScrolling(root, selector = ".math-display") {
  const update = (box) => {
    if (!box.isConnected || box.offsetParent === null) return; // hidden (a step not on show): keep its last state
    const scrolls = scrollsSideways(box);
    if (scrolls && box.dataset.keys !== "scroll") {
      box.tabIndex = 0;
      box.dataset.keys = "scroll";
    } else if (!scrolls && box.dataset.keys === "scroll") {
      box.removeAttribute("tabindex");
      delete box.dataset.keys;
    }
  };
  const boxes = [...root.querySelectorAll(selector)];
  if (typeof ResizeObserver === "undefined") {
    boxes.forEach(update);
    return null;
  }
  const observer = new ResizeObserver((entries) => entries.forEach((entry) => update(entry.target)));
  boxes.forEach((box) => observer.observe(box));
  return observer;
}
