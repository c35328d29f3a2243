"""Put chosen frames of rendered GIFs side by side in one PNG (two per row).

    python docs/evolvability/frames.py OUT.png A.gif:10 A.gif:16 B.gif:10 B.gif:16
"""

import sys

from PIL import Image


def frame(spec: str) -> Image.Image:
    path, index = spec.rsplit(":", 1)
    gif = Image.open(path)
    gif.seek(int(index))
    return gif.convert("RGB")


def main():
    out, frames = sys.argv[1], [frame(spec) for spec in sys.argv[2:]]
    width, height = frames[0].size
    rows = (len(frames) + 1) // 2
    sheet = Image.new("RGB", (2 * width, rows * height), "white")
    for i, picture in enumerate(frames):
        sheet.paste(picture, ((i % 2) * width, (i // 2) * height))
    sheet.save(out)


if __name__ == "__main__":
    main()
