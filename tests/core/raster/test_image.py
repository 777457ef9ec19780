"""Reading images (every format and mode the issue lists) and turning them into figure masks.

Fixtures are written to tmp_path with Pillow; the expected masks are the shapes drawn into them.
"""

from __future__ import annotations

import struct
import zlib

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from PIL import Image

from medialedit.core.errors import ImageError
from medialedit.core.raster import MaskOptions, SourceImage, clean_specks, figure_mask, read_image

H, W = 40, 50


def shape_mask() -> np.ndarray:
    """An L-shaped figure away from the border."""
    m = np.zeros((H, W), bool)
    m[8:32, 10:20] = True
    m[24:32, 10:38] = True
    return m


def grey_picture(fg: int = 20, bg: int = 235) -> np.ndarray:
    return np.where(shape_mask(), fg, bg).astype(np.uint8)


def save(path, array: np.ndarray, mode: str | None = None, **kw) -> str:
    im = Image.fromarray(array)
    if mode == "1":
        im = im.convert(mode, dither=Image.Dither.NONE)
    elif mode is not None:
        im = im.convert(mode)
    im.save(path, **kw)
    return str(path)


# ---------------------------------------------------------------------------------------------- formats


@pytest.mark.parametrize(
    "name, mode",
    [("g.png", "L"), ("g.bmp", "L"), ("g.tif", "L"), ("g.gif", "P"), ("b.png", "1"), ("rgb.bmp", "RGB"),
     ("rgb.tif", "RGB"), ("p.png", "P"), ("rgb.png", "RGB")],
)
def test_lossless_formats_give_the_drawn_figure(tmp_path, name, mode):
    path = save(tmp_path / name, grey_picture(), mode)
    image = read_image(path)
    assert (image.width, image.height) == (W, H)
    assert image.rgba.shape == (H, W, 4) and image.rgba.dtype == np.uint8
    assert image.path == path and not image.has_alpha
    assert np.array_equal(figure_mask(image), shape_mask())


def test_grey_values_are_exact(tmp_path):
    pic = grey_picture(17, 201)
    image = read_image(save(tmp_path / "g.png", pic))
    assert image.mode == "L" and not image.is_colour
    assert np.array_equal(image.values, pic / 255.0)
    assert np.array_equal(image.rgba[..., 0], pic) and np.all(image.rgba[..., 3] == 255)


@pytest.mark.parametrize("ext", ["png", "tif"])
def test_sixteen_bit_precision_is_kept(tmp_path, ext):
    """Figure 30000, background 30100 (out of 65535): they fall into one 8-bit level, but not in 16 bits."""
    raw = np.where(shape_mask(), 30000, 30100).astype(np.uint16)
    raw[0, 0] = 30101  # a low bit that 8 bits would lose
    path = save(tmp_path / f"g16.{ext}", raw)
    image = read_image(path)
    assert image.mode.startswith("I")
    assert np.array_equal(np.round(image.values * 65535).astype(np.uint16), raw)
    assert np.array_equal(figure_mask(image), shape_mask())


def test_float_and_32_bit_tiff(tmp_path):
    f = np.where(shape_mask(), 0.25, 0.75).astype(np.float32)
    f[0, 0] = 0.7500001  # float precision is kept
    image = read_image(save(tmp_path / "f.tif", f))
    assert image.mode == "F"
    assert np.array_equal(image.values, f.astype(np.float64))
    assert np.array_equal(figure_mask(image), shape_mask())
    i32 = np.where(shape_mask(), 1000, 50000).astype(np.int32)
    image = read_image(save(tmp_path / "i.tif", i32))
    assert image.mode.startswith("I")
    assert np.array_equal(np.round(image.values * 65535), i32)
    assert np.array_equal(figure_mask(image), shape_mask())


@pytest.mark.parametrize("mode", ["L", "RGB", "CMYK"])
def test_jpeg(tmp_path, mode):
    path = save(tmp_path / f"j_{mode}.jpg", grey_picture(0, 255), mode, quality=95)
    image = read_image(path)
    assert image.mode == mode
    assert np.array_equal(figure_mask(image), shape_mask())


def test_jpeg_orientation_tag_is_applied(tmp_path):
    im = Image.fromarray(grey_picture(0, 255))
    exif = Image.Exif()
    exif[0x0112] = 6  # "rotate 90 degrees clockwise to display"
    path = str(tmp_path / "rot.jpg")
    im.save(path, exif=exif, quality=95)
    image = read_image(path)
    assert (image.width, image.height) == (H, W)
    assert np.array_equal(figure_mask(image), np.rot90(shape_mask(), -1))


def test_animated_gif_uses_first_frame(tmp_path):
    first = grey_picture()
    other = np.full((H, W), 235, np.uint8)
    other[2:10, 30:45] = 20
    frames = [Image.fromarray(first).convert("P"), Image.fromarray(other).convert("P")]
    path = str(tmp_path / "anim.gif")
    frames[0].save(path, save_all=True, append_images=frames[1:], duration=100, loop=0)
    with Image.open(path) as im:
        assert getattr(im, "n_frames", 1) == 2
    assert np.array_equal(figure_mask(read_image(path)), shape_mask())


def test_palette_colours_survive(tmp_path):
    rgb = np.zeros((H, W, 3), np.uint8)
    rgb[:] = (10, 200, 30)
    rgb[shape_mask()] = (220, 20, 140)
    path = str(tmp_path / "pal.png")
    Image.fromarray(rgb).convert("P", palette=Image.Palette.ADAPTIVE, colors=4).save(path)
    image = read_image(path)
    assert image.mode == "P" and image.is_colour
    assert np.array_equal(image.rgba[..., :3], rgb)
    assert np.array_equal(figure_mask(image), shape_mask())


def test_one_by_one_image_reads_but_has_no_figure(tmp_path):
    image = read_image(save(tmp_path / "one.png", np.zeros((1, 1), np.uint8)))
    assert (image.width, image.height) == (1, 1)
    with pytest.raises(ImageError):
        figure_mask(image)


# ---------------------------------------------------------------------------------------------- masking


def test_polarity_black_on_white_and_white_on_black(tmp_path):
    dark_on_light = read_image(save(tmp_path / "a.png", grey_picture(20, 235)))
    light_on_dark = read_image(save(tmp_path / "b.png", grey_picture(235, 20)))
    assert np.array_equal(figure_mask(dark_on_light), shape_mask())
    assert np.array_equal(figure_mask(light_on_dark), shape_mask())
    assert np.array_equal(figure_mask(light_on_dark, invert=True), ~shape_mask())


def test_alpha_channel_decides_when_meaningful(tmp_path):
    rgba = np.zeros((H, W, 4), np.uint8)
    rgba[..., :3] = (90, 90, 90)  # the same colour everywhere: only alpha tells the figure
    rgba[..., 3] = np.where(shape_mask(), 255, 0)
    rgba[0, 0, 3] = 100  # a semi-transparent pixel below one half
    image = read_image(save(tmp_path / "a.png", rgba))
    assert image.has_alpha
    assert np.array_equal(figure_mask(image), shape_mask())
    # A threshold applies to the alpha: at 0.3 the semi-transparent pixel (100/255 = 0.39) joins.
    expected = shape_mask()
    expected[0, 0] = True
    assert np.array_equal(figure_mask(image, threshold=0.3), expected)


def test_grey_alpha_mode(tmp_path):
    la = np.zeros((H, W, 2), np.uint8)
    la[..., 0] = 128
    la[..., 1] = np.where(shape_mask(), 255, 0)
    image = read_image(save(tmp_path / "la.png", la, "LA"))
    assert image.mode == "LA" and image.has_alpha
    assert np.array_equal(figure_mask(image), shape_mask())


def test_gif_transparency_is_alpha(tmp_path):
    pal = np.where(shape_mask(), 1, 0).astype(np.uint8)
    im = Image.fromarray(pal).convert("P")
    im.putpalette([200, 200, 200, 200, 200, 200] + [0] * 762)  # the same grey for both indices
    path = str(tmp_path / "t.gif")
    im.save(path, transparency=0)
    image = read_image(path)
    assert image.has_alpha
    assert np.array_equal(figure_mask(image), shape_mask())


def test_opaque_alpha_is_ignored(tmp_path):
    rgba = np.dstack([grey_picture()] * 3 + [np.full((H, W), 255, np.uint8)])
    image = read_image(save(tmp_path / "opaque.png", rgba))
    assert not image.has_alpha
    assert np.array_equal(figure_mask(image), shape_mask())


def test_textured_object_with_background_luminance_comes_out_whole(tmp_path):
    """Object colours have (about) the grey background's luminance, so a luminance threshold would tear
    the object apart; the distance from the background colour does not."""
    rgb = np.full((H, W, 3), 128, np.uint8)
    ys, xs = np.nonzero(shape_mask())
    texture = np.where(((xs + ys) % 2 == 0)[:, None], [[200, 100, 90]], [[60, 150, 140]])
    rgb[ys, xs] = texture
    luminance = rgb @ np.array([0.299, 0.587, 0.114])
    assert np.abs(luminance[shape_mask()] - 128).max() < 7
    image = read_image(save(tmp_path / "tex.png", rgb))
    assert image.is_colour
    assert np.array_equal(figure_mask(image), shape_mask())


def test_explicit_threshold_overrides_otsu():
    grey = np.full((H, W), 1.0)
    grey[shape_mask()] = 0.6
    grey[8:32, 10:20] = 0.2  # the upright bar is darker than the foot
    image = SourceImage.from_array(grey)
    assert np.array_equal(figure_mask(image, threshold=0.8), shape_mask())
    bar = np.zeros((H, W), bool)
    bar[8:32, 10:20] = True
    assert np.array_equal(figure_mask(image, threshold=0.4), bar)


def test_min_speck_removes_specks_and_fills_pinholes():
    m = np.zeros((30, 30), bool)
    m[5:20, 5:20] = True
    m[10, 10] = False  # pinhole of 1
    m[14:16, 14:17] = False  # hole of 6
    m[25, 25:28] = True  # speck of 3
    m[22:25, 2:6] = True  # blob of 12
    out = clean_specks(m, 5)
    expected = m.copy()
    expected[10, 10] = True
    expected[25, 25:28] = False
    assert np.array_equal(out, expected)
    image = SourceImage.from_array(~m)  # the figure is dark: black on white
    assert np.array_equal(figure_mask(image, min_speck=5), expected)
    expected[14:16, 14:17] = True  # at 7 the hole of 6 goes too
    assert np.array_equal(figure_mask(image, min_speck=7), expected)
    assert np.array_equal(figure_mask(image, min_speck=0), m)


# ---------------------------------------------------------------------------------------------- refusals


def test_empty_and_full_masks_are_refused():
    image = SourceImage.from_array(grey_picture() / 255.0)
    with pytest.raises(ImageError, match="empty"):
        figure_mask(image, threshold=0.0)
    with pytest.raises(ImageError, match="whole image"):
        figure_mask(image, threshold=0.0, invert=True)
    with pytest.raises(ImageError, match="uniform"):
        figure_mask(SourceImage.from_array(np.full((5, 5), 0.5)))


@pytest.mark.parametrize("threshold", [-0.1, 1.5, float("nan")])
def test_bad_threshold_is_refused(threshold):
    with pytest.raises(ImageError, match="threshold"):
        figure_mask(SourceImage.from_array(grey_picture()), threshold=threshold)


def test_bad_speck_size_is_refused():
    with pytest.raises(ImageError, match="speck"):
        figure_mask(SourceImage.from_array(grey_picture()), min_speck=-1)


def _png_header_only(width: int, height: int) -> bytes:
    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    ihdr = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(b"\0" * 16)) + chunk(
        b"IEND", b""
    )


def test_huge_header_is_refused_before_decoding(tmp_path):
    """A PNG claiming 100000 x 100000 pixels with almost no data: refused by its header (the message names
    the limit), not by a decoding failure or Pillow's decompression-bomb error."""
    path = tmp_path / "huge.png"
    path.write_bytes(_png_header_only(100_000, 100_000))
    with pytest.raises(ImageError, match="100000 x 100000 pixels is above the limit"):
        read_image(path)


def test_pixel_limit_is_overridable(tmp_path):
    path = save(tmp_path / "g.png", grey_picture())
    with pytest.raises(ImageError, match="above the limit of 1,999 pixels"):
        read_image(path, max_pixels=1999)
    assert read_image(path, max_pixels=H * W).width == W
    assert read_image(path, max_pixels=None).width == W


def test_pillow_bomb_check_does_not_hide_our_limit(tmp_path):
    """Above Pillow's own decompression-bomb size (about 89 MP) our limit still decides and speaks."""
    path = tmp_path / "big.png"
    path.write_bytes(_png_header_only(20_000, 10_000))
    with pytest.raises(ImageError, match="20000 x 10000 pixels is above the limit"):
        read_image(path)
    # Allowed by a raised limit, the (missing) data is what fails, still as an ImageError.
    with pytest.raises(ImageError, match="cannot read"):
        read_image(path, max_pixels=300_000_000)


@pytest.mark.parametrize("ext", ["png", "jpg", "gif", "bmp", "tif"])
def test_truncated_files_are_refused(tmp_path, ext):
    full = tmp_path / f"full.{ext}"
    rng = np.random.default_rng(0)
    save(full, rng.integers(0, 255, (H, W, 3), dtype=np.uint8), "P" if ext == "gif" else None)
    data = full.read_bytes()
    cut = tmp_path / f"cut.{ext}"
    cut.write_bytes(data[: len(data) // 2])
    with pytest.raises(ImageError):
        read_image(cut)


@pytest.mark.parametrize(
    "content", [b"", b"hello, this is plain text and not an image\n", b"\x89PNG\r\n\x1a\n garbage"]
)
def test_non_images_are_refused(tmp_path, content):
    path = tmp_path / "fake.png"
    path.write_bytes(content)
    with pytest.raises(ImageError):
        read_image(path)


def test_missing_file_and_folder_are_refused(tmp_path):
    with pytest.raises(ImageError, match="no such file"):
        read_image(tmp_path / "nothing.png")
    with pytest.raises(ImageError, match="folder"):
        read_image(tmp_path)


def test_refusal_messages_are_one_line(tmp_path):
    path = tmp_path / "fake.png"
    path.write_bytes(b"not\nan\nimage")
    with pytest.raises(ImageError) as info:
        read_image(path)
    assert "\n" not in str(info.value)


# ---------------------------------------------------------------------------------------------- options


def test_mask_options_round_trip_and_apply():
    opts = MaskOptions(threshold=0.25, invert=True, min_speck=3)
    assert MaskOptions.from_dict(opts.to_dict()) == opts
    image = SourceImage.from_array(grey_picture())
    assert np.array_equal(opts.apply(image), figure_mask(image, threshold=0.25, invert=True, min_speck=3))
    with pytest.raises(ImageError):
        MaskOptions.from_dict({"threshold": "abc"})
    for bad in ({"threshold": 3}, {"invert": "false"}, {"min_speck": 2.5}, {"min_speck": -1}, {"threshold": True}):
        with pytest.raises(ImageError):
            MaskOptions.from_dict(bad)
    assert MaskOptions.from_dict({}) == MaskOptions()


def test_from_array_kinds():
    m = shape_mask()
    for arr in (~m, (~m).astype(np.uint8) * 255, (~m).astype(np.uint16) * 65535, (~m).astype(float)):
        assert np.array_equal(figure_mask(SourceImage.from_array(arr)), m)
    rgb = np.dstack([grey_picture()] * 3)
    assert np.array_equal(figure_mask(SourceImage.from_array(rgb)), m)
    with pytest.raises(ImageError):
        SourceImage.from_array(np.zeros((3, 3, 7)))


# ---------------------------------------------------------------------------------------------- fuzzing


def _fixture_bytes(ext: str) -> bytes:
    import io

    rng = np.random.default_rng(1)
    im = Image.fromarray(rng.integers(0, 255, (12, 16, 3), dtype=np.uint8))
    if ext == "gif":
        im = im.convert("P")
    buf = io.BytesIO()
    im.save(buf, format={"jpg": "JPEG", "tif": "TIFF"}.get(ext, ext.upper()))
    return buf.getvalue()


@pytest.mark.parametrize("ext", ["png", "jpg", "gif", "bmp", "tif"])
@given(data=st.data())
def test_damaged_files_read_or_refuse_cleanly(tmp_path_factory, ext, data):
    """Any damage to a file: either it still decodes to a consistent image, or ImageError, never
    another exception."""
    raw = bytearray(_fixture_bytes(ext))
    edits = data.draw(st.lists(st.tuples(st.integers(0, len(raw) - 1), st.integers(0, 255)), max_size=6))
    for pos, value in edits:
        raw[pos] = value
    cut = data.draw(st.integers(0, len(raw)))
    path = tmp_path_factory.mktemp("fuzz") / f"x.{ext}"
    path.write_bytes(bytes(raw[:cut]))
    try:
        image = read_image(path, max_pixels=10_000)
    except ImageError as err:
        assert "\n" not in str(err)
        return
    assert image.rgba.shape == (image.height, image.width, 4)
    assert image.values.shape[:2] == (image.height, image.width)
    assert np.all((image.values >= 0) & (image.values <= 1))
