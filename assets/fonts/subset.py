#!/usr/bin/env python3
"""Regenerates DejaVuSans-UI.ttf, the visualiser's fallback font, from DejaVuSans.ttf.

The UI draws with egui's own fonts (Ubuntu-Light, and the egui-icons of its special
emojis); this subset carries only the glyphs of the blocks below that those two lack: the
paper's ϑ, the other Greek symbols, common combining accents (u̇, ü̇), sub- and
superscripts, primes and double bars, the common math operators and arrows, the playback
triangles and markers. The paper's
figures keep the whole DejaVuSans.ttf. Glyph outlines, hinting and layout tables are
DejaVu's unchanged (the same pixels as the whole font); its licence stays in the font's
name table and in DejaVuSans-LICENSE.txt.

Run from the repository root, after `cargo fetch` (egui's fonts come from the
epaint_default_fonts crate at the version in Cargo.lock):

    pip install fonttools==4.69.1
    python3 assets/fonts/subset.py

tests/fonts.rs checks that every non-ASCII character of the UI's strings is in egui's
fonts or in this subset; a new label with a glyph outside both fails there.
"""

import glob
import os
import re
import sys

from fontTools import subset
from fontTools.ttLib import TTFont

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))

# Code point ranges (inclusive) the UI may write; DejaVu's glyphs in them that egui's
# fonts lack are kept.
BLOCKS = [
    (0x0300, 0x0308),  # combining grave, acute, circumflex, tilde, macron, overline, breve, dot, diaeresis: u̇ ü̇ x̄
    (0x030A, 0x030A),  # combining ring above
    (0x030C, 0x030C),  # combining caron
    (0x0323, 0x0323),  # combining dot below
    (0x0331, 0x0332),  # combining macron below, low line
    (0x0338, 0x0338),  # combining long solidus (a struck-through relation)
    (0x0370, 0x03CE),  # Greek letters (egui's font has the basic ones)
    (0x03D0, 0x03D7),  # Greek symbols: ϐ ϑ ϒ ϕ ϖ
    (0x03F0, 0x03F6),  # Greek symbols: ϰ ϱ ϵ ϶
    (0x1D2C, 0x1D6A),  # modifier letters: ᵀ ᵢ ᵣ ᵥ (the superscript and subscript letters)
    (0x2010, 0x2027),  # dashes, quotes, daggers, bullets, ellipsis, ‖
    (0x2030, 0x203E),  # per mille, primes ′ ″ ‴, ‹ ›, overline
    (0x2044, 0x2044),  # fraction slash
    (0x2057, 0x2057),  # quadruple prime
    (0x2070, 0x209C),  # superscripts and subscripts: ⁰ ⁴ ⁻ ₀ ₁ ₋ ₙ
    (0x2102, 0x2103),  # ℂ ℃
    (0x210E, 0x210F),  # ℎ ℏ
    (0x2113, 0x2113),  # ℓ
    (0x2115, 0x2115),  # ℕ
    (0x211D, 0x211D),  # ℝ
    (0x2124, 0x2124),  # ℤ
    (0x2126, 0x2126),  # Ω (ohm)
    (0x212B, 0x212B),  # Å (angstrom)
    (0x2150, 0x215E),  # vulgar fractions: ⅓ ⅔ ⅛
    (0x2190, 0x2199),  # arrows: ← ↑ → ↓ ↔ ↕
    (0x21D0, 0x21D5),  # double arrows: ⇐ ⇒ ⇔
    (0x2200, 0x220D),  # ∀ ∂ ∃ ∅ ∆ ∇ ∈ ∉ ∋
    (0x220F, 0x222E),  # ∏ ∑ − ∓ ∕ ∗ ∘ ∙ √ ∛ ∝ ∞ ∠ ∣ ∥ ∧ ∨ ∩ ∪ ∫ ∬ ∮
    (0x2234, 0x223D),  # ∴ ∵ ∶ ∷ ∼ ∽
    (0x2241, 0x2255),  # ≁ ≃ ≅ ≈ ≉ ≍ ≐ ≔
    (0x225C, 0x225F),  # ≜ ≝ ≟
    (0x2260, 0x2273),  # ≠ ≡ ≢ ≤ ≥ ≦ ≧ ≪ ≫ ≮ ≯ ≰ ≱ ≲ ≳
    (0x227A, 0x227B),  # ≺ ≻
    (0x2282, 0x228B),  # ⊂ ⊃ ⊄ ⊅ ⊆ ⊇ ⊊ ⊋
    (0x2295, 0x2299),  # ⊕ ⊖ ⊗ ⊘ ⊙
    (0x22A2, 0x22A5),  # ⊢ ⊣ ⊤ ⊥
    (0x22C0, 0x22C6),  # ⋀ ⋁ ⋂ ⋃ ⋄ ⋅ ⋆
    (0x22EE, 0x22F1),  # ⋮ ⋯ ⋰ ⋱
    (0x2300, 0x2300),  # ⌀ (diameter)
    (0x2308, 0x230B),  # ⌈ ⌉ ⌊ ⌋
    (0x25A0, 0x25A1),  # ■ □
    (0x25AA, 0x25AB),  # ▪ ▫
    (0x25B2, 0x25C7),  # ▲ △ ▶ ▷ ▸ ► ▼ ▽ ◀ ◁ ◂ ◄ ◆ ◇ (playback and markers)
    (0x25CB, 0x25CB),  # ○
    (0x25CF, 0x25CF),  # ●
    (0x25E6, 0x25E6),  # ◦
    (0x25FB, 0x25FE),  # ◻ ◼ ◽ ◾
]


def egui_fonts():
    """The cmaps of egui's Ubuntu-Light and egui-icons at Cargo.lock's version."""
    lock = open(os.path.join(ROOT, "Cargo.lock"), encoding="utf-8").read()
    version = re.search(r'name = "epaint_default_fonts"\nversion = "([^"]+)"', lock).group(1)
    cargo_home = os.environ.get("CARGO_HOME", os.path.expanduser("~/.cargo"))
    pattern = f"{cargo_home}/registry/src/*/epaint_default_fonts-{version}/fonts/"
    found = glob.glob(pattern)
    if not found:
        sys.exit(f"subset.py: no {pattern} (run `cargo fetch` first)")
    covered = set()
    for name in ("Ubuntu-Light.ttf", "egui-icons.ttf"):
        covered |= set(TTFont(os.path.join(found[0], name)).getBestCmap())
    return covered


def main():
    source = os.path.join(HERE, "DejaVuSans.ttf")
    target = os.path.join(HERE, "DejaVuSans-UI.ttf")
    dejavu = TTFont(source).getBestCmap()
    covered = egui_fonts()
    wanted = [
        c
        for first, last in BLOCKS
        for c in range(first, last + 1)
        if c in dejavu and c not in covered
    ]
    options = subset.Options()
    options.layout_features = ["*"]  # egui shapes text (kerning, marks): keep them all
    options.name_IDs = ["*"]  # the copyright and licence records stay in the font
    options.drop_tables += ["MATH", "FFTM"]
    # recalcTimestamp=False: the head table keeps DejaVu's date, so every run writes the
    # same bytes.
    font = TTFont(source, recalcTimestamp=False)
    subsetter = subset.Subsetter(options)
    subsetter.populate(unicodes=wanted)
    subsetter.subset(font)
    font.save(target)
    print(f"subset.py: {len(wanted)} code points, {os.path.getsize(target)} bytes -> {target}")


if __name__ == "__main__":
    main()
