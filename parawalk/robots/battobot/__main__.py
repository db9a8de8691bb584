"""``python -m parawalk.robots.battobot`` regenerates the MJCF assets from the description."""

from parawalk.robots.battobot import VARIANT_FILES, generate

for variant, text in generate().items():
    print(f"wrote {VARIANT_FILES[variant]} ({len(text)} bytes)")
