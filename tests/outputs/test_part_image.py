"""``analyze --png FILE``: a picture of the part (shaded, centre of mass, principal axes in red,
green and blue with their moments, a scale bar), never over an existing file."""

import numpy as np
import pytest

from meshtumble.cli import main


def test_the_picture_shows_the_part_and_its_three_axes(tmp_path, capsys):
    from PIL import Image

    path = tmp_path / "part.png"
    assert main(["analyze", "t-handle", "--png", str(path)]) == 0
    image = np.asarray(Image.open(path).convert("RGB")).astype(int)
    for color in ((0xD6, 0x27, 0x28), (0x2C, 0xA0, 0x2C), (0x1F, 0x77, 0xB4)):  # I1, I2, I3
        assert (np.abs(image - color).sum(axis=2) < 30).sum() > 40  # none without the axis (I2 runs inside the bar)
    grey = np.abs(image - np.array([0.62, 0.66, 0.72]) * 255 * 0.9).sum(axis=2) < 60  # the lit part
    assert grey.sum() > 2000


@pytest.mark.parametrize("name, message", [("part.jpg", "ending in .png"), ("no/such/x.png", "does not exist")])
def test_a_bad_png_is_refused_before_any_work(tmp_path, capsys, name, message):
    assert main(["analyze", "t-handle", "--png", str(tmp_path / name)]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1 and list(tmp_path.iterdir()) == []


def test_an_existing_png_is_not_overwritten(tmp_path, capsys):
    path = tmp_path / "part.png"
    path.write_bytes(b"mine")
    assert main(["analyze", "t-handle", "--png", str(path)]) == 2
    assert "already exists" in capsys.readouterr().err and path.read_bytes() == b"mine"


def test_every_run_folder_has_a_picture_of_its_part(tmp_path, capsys):
    from PIL import Image

    assert main(["simulate", "--duration", "0.2", "--out", str(tmp_path), "--no-record", "--no-gltf"]) == 0
    (folder,) = tmp_path.iterdir()
    with Image.open(folder / "part.png") as image:
        assert image.format == "PNG" and image.size[0] > 400
