import matplotlib.image

from hfa.cli import main


def test_camera_views_writes_a_png_of_both_views(tmp_path, capsys):
    out = tmp_path / "views" / "pose3.png"
    assert main(["camera-views", "--pose", "3", "--out", str(out)]) == 0
    image = matplotlib.image.imread(out)
    assert image.shape[0] > 300 and image.shape[1] > 2 * image.shape[0]
    assert capsys.readouterr().out.strip() == str(out)
    assert [p.name for p in out.parent.iterdir()] == ["pose3.png"]  # no temporary left behind


def test_camera_views_refuses_a_bad_pose(tmp_path, capsys):
    assert main(["camera-views", "--pose", "1,2", "--out", str(tmp_path / "x.png")]) == 2
    assert "--pose" in capsys.readouterr().err
    assert not (tmp_path / "x.png").exists()
