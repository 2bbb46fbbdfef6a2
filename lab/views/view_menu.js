// The 3D view's own menu: one labelled toolbar of text buttons (fit, follow, top and side views, full screen,
// save the frame as a PNG), in place of meshcat's developer panel.  Arrow keys move between its buttons, so the
// toolbar is one stop in the Tab order.

import { download } from "../dom.js";

const BUTTONS = [
  ["fit", "Fit view", "Frame the whole run from the scene's own angle"],
  ["follow", "Follow the robot", "Keep the robot in the middle while it moves"],
  ["top", "Top view", "Look straight down, north up"],
  ["side", "Side view", "Look along +y, from the -y side"],
  ["fullscreen", "Full screen", "Show this figure on the whole screen"],
  ["png", "Save PNG", "Download the frame on show as a PNG image"],
];

/** A file name's part from free text: "Case II: tracking" -> "case-ii-tracking". */
export function fileNamePart(text) {
  return String(text).toLowerCase().replace(/[^a-z0-9]+/g, "-").replace(/^-+|-+$/g, "") || "view";
}

export class ViewMenu {
  /**
   * `figure` the 3D view's figure (what full screen shows), `view` its MeshcatView, `name` the file name's stem of
   * a saved PNG, `onFrameTime()` the time [s] on show (for the file name), `follows` what "Follow" keeps in the
   * middle ("robot" or "payload").
   */
  constructor(figure, view, { name = "view", onFrameTime = () => 0, follows = "robot" } = {}) {
    this.figure = figure;
    this.view = view;
    this.name = name;
    this.onFrameTime = onFrameTime;
    this.root = document.createElement("div");
    this.root.className = "view-menu";
    this.root.setAttribute("role", "toolbar");
    this.root.setAttribute("aria-label", "3D view");
    for (const [key, text, title] of BUTTONS) {
      const button = document.createElement("button");
      button.type = "button";
      button.className = `view-${key}`;
      button.dataset.action = key;
      button.textContent = key === "follow" ? `Follow the ${follows}` : text;
      button.title = key === "follow" ? title.replace("robot", follows) : title;
      button.tabIndex = -1;
      this.root.appendChild(button);
    }
    this.buttons = [...this.root.querySelectorAll("button")];
    this.buttons[0].tabIndex = 0;
    this.message = document.createElement("span");
    this.message.className = "view-menu-message";
    this.message.setAttribute("role", "status");
    this.root.appendChild(this.message);
    this.followButton = this.root.querySelector(".view-follow");
    this.followButton.setAttribute("aria-pressed", "false");
    this.fullscreenButton = this.root.querySelector(".view-fullscreen");
    this.root.addEventListener("click", (event) => {
      const button = event.target.closest("button");
      if (button) this.act(button.dataset.action);
    });
    this.root.addEventListener("keydown", (event) => this.onKey(event));
    this.root.addEventListener("focusin", (event) => {
      if (event.target.tagName === "BUTTON") this.rove(event.target);
    });
    document.addEventListener("fullscreenchange", () => {
      const full = document.fullscreenElement === this.figure;
      this.fullscreenButton.textContent = full ? "Exit full screen" : "Full screen";
      this.figure.classList.toggle("is-fullscreen", full);
    });
  }

  /** The toolbar's one Tab stop is the button last used. */
  rove(button) {
    for (const b of this.buttons) b.tabIndex = b === button ? 0 : -1;
  }

  onKey(event) {
    const at = this.buttons.indexOf(document.activeElement);
    if (at < 0) return;
    const n = this.buttons.length;
    const next = { ArrowRight: (at + 1) % n, ArrowDown: (at + 1) % n, ArrowLeft: (at + n - 1) % n,
      ArrowUp: (at + n - 1) % n, Home: 0, End: n - 1 }[event.key];
    if (next === undefined) return;
    event.preventDefault();
    this.rove(this.buttons[next]);
    this.buttons[next].focus();
  }

  say(text) {
    this.message.textContent = text;
  }

  setFollow(on) {
    const following = this.view.setFollow(on);
    this.followButton.setAttribute("aria-pressed", String(following));
    return following;
  }

  act(action) {
    this.say("");
    if (action === "fit") {
      this.setFollow(false);
      this.view.fit();
    } else if (action === "follow") this.setFollow(this.followButton.getAttribute("aria-pressed") !== "true");
    else if (action === "top") this.view.topView();
    else if (action === "side") this.view.sideView();
    else if (action === "fullscreen") this.toggleFullscreen();
    else if (action === "png") this.savePNG();
  }

  toggleFullscreen() {
    if (document.fullscreenElement === this.figure) {
      document.exitFullscreen().catch((error) => this.say(`Could not leave full screen (${error.message}).`));
      return;
    }
    if (typeof this.figure.requestFullscreen !== "function" || document.fullscreenEnabled === false) {
      this.say("This browser does not allow full screen here; zoom the page instead (Ctrl and +).");
      return;
    }
    this.figure.requestFullscreen().catch((error) => {
      this.say(`The browser refused full screen (${error.message}); zoom the page instead (Ctrl and +).`);
    });
  }

  /** Download the frame on show as `<name>-t<time>s.png`. */
  savePNG() {
    const name = `${this.name}-t${Number(this.onFrameTime() || 0).toFixed(2)}s.png`;
    download(this.view.capturePNG(), name);
    this.say(`Saved ${name}.`);
  }
}
