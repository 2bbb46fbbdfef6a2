// Axis ticks and number texts for the plots (the canvas, the SVG export and the text alternative share them).
// Plain functions of numbers: no DOM, no physics.

const SUPERSCRIPT = { "-": "⁻", 0: "⁰", 1: "¹", 2: "²", 3: "³", 4: "⁴", 5: "⁵", 6: "⁶", 7: "⁷", 8: "⁸", 9: "⁹" };

/** "10⁻³" for exponent -3, "1" for 0, "10" for 1. */
export function powerOfTenLabel(exponent) {
  if (exponent === 0) return "1";
  if (exponent === 1) return "10";
  return `10${String(exponent).split("").map((c) => SUPERSCRIPT[c]).join("")}`;
}

/**
 * A log axis's range snapped out to whole decades: [10^floor(log10 min), 10^ceil(log10 max)], one decade each
 * side of a constant; [1e-3, 1] (an empty axis) when nothing positive is there.
 *
 *     decadeRange(0.002, 0.3) -> [0.001, 1]
 */
export function decadeRange(min, max) {
  if (!(min > 0) || !(max > 0) || !Number.isFinite(min) || !Number.isFinite(max)) return [1e-3, 1];
  let low = Math.floor(Math.log10(min) + 1e-9), high = Math.ceil(Math.log10(max) - 1e-9);
  if (high <= low) { low -= 1; high += 1; }
  return [Number(`1e${low}`), Number(`1e${high}`)];
}

/**
 * The exponents k of the ticks of a log axis from min to max (> 0): powers of ten only, every `stride`-th decade so
 * that neighbouring labels are at least `minSpacing` px apart on an axis `pixels` long.
 *
 *     decadeTicks(1e-12, 1, 120, 18) -> [-12, -10, -8, -6, -4, -2, 0]
 */
export function decadeTicks(min, max, pixels, minSpacing = 18) {
  if (!(min > 0) || !(max > 0) || max < min) return [];
  const low = Math.ceil(Math.log10(min) - 1e-9), high = Math.floor(Math.log10(max) + 1e-9);
  const decades = Math.max(Math.log10(max) - Math.log10(min), 1e-9);
  const perDecade = pixels / decades;
  const stride = Math.max(1, Math.ceil(minSpacing / Math.max(perDecade, 1e-9)));
  const out = [];
  // a stride that keeps the labels on multiples of itself reads best (10⁻¹², 10⁻⁸, 10⁻⁴, 1)
  for (let k = Math.ceil(low / stride) * stride; k <= high; k += stride) out.push(k);
  if (out.length === 0 && low <= high) out.push(low);
  return out;
}

/** Linear ticks at 1, 2 or 5 times a power of ten, about `count` of them over [min, max]. */
export function niceTicks(min, max, count = 5) {
  if (!Number.isFinite(min) || !Number.isFinite(max)) return [];
  if (max <= min) return [min];
  const raw = (max - min) / Math.max(1, count);
  const power = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 5, 10].map((m) => m * power).find((s) => s >= raw * 0.999) || 10 * power;
  const out = [];
  for (let v = Math.ceil(min / step - 1e-9) * step; v <= max + step * 1e-9; v += step) out.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  return out.map((v) => Number(v.toPrecision(12)));
}

/** A tick's text on a linear axis with ticks `step` apart: as few decimals as the step needs. */
export function tickLabel(value, step) {
  if (value === 0) return "0";
  const size = Math.abs(value);
  if (size >= 1e5 || size < 1e-3) return value.toExponential(Math.max(0, Math.min(3, -Math.floor(Math.log10(step)) + Math.floor(Math.log10(size))))).replace("e+", "e");
  const decimals = Math.max(0, Math.min(6, -Math.floor(Math.log10(step) + 1e-9)));
  return value.toFixed(decimals);
}

/** A value in a text alternative: four significant digits, "−" as the minus sign. */
export function numberText(value) {
  if (value === null || value === undefined || !Number.isFinite(value)) return "none";
  const text = Math.abs(value) !== 0 && (Math.abs(value) < 1e-3 || Math.abs(value) >= 1e5)
    ? value.toExponential(3).replace(/\.?0+e/, "e").replace("e+", "e")
    : String(Number(value.toPrecision(4)));
  return text.replace("-", "−");
}
