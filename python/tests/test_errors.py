"""Bad input and bad settings become Python exceptions naming the file and line, or the setting."""
import shutil

import pytest

import walkcompass
from conftest import SAMPLE


@pytest.fixture
def bad_trace(tmp_path):
    d = tmp_path / "bad"
    shutil.copytree(SAMPLE, d)
    lines = (d / "accelerometer.csv").read_text().splitlines()
    lines[2] = "0.01,7.4,not-a-number,4.5"  # line 3 of the file
    (d / "accelerometer.csv").write_text("\n".join(lines) + "\n")
    return d


def test_strict_bad_row_names_file_and_line(bad_trace):
    with pytest.raises(walkcompass.InputError) as e:
        walkcompass.read(bad_trace, strict=True)
    assert e.value.file.endswith("accelerometer.csv")
    assert e.value.line == 3
    assert str(e.value).startswith(f"{e.value.file}:3: ")
    with pytest.raises(walkcompass.InputError):
        walkcompass.run(bad_trace, strict=True)


def test_bad_row_counted_without_strict(bad_trace):
    streams = walkcompass.read(bad_trace).summary["streams"].set_index("name")
    assert streams.loc["accelerometer", "rejected"] == 1
    assert streams.loc["accelerometer", "reasons"][0]["lines"] == [3]


def test_missing_path(tmp_path):
    with pytest.raises(walkcompass.InputError) as e:
        walkcompass.run(tmp_path / "nothing-here")
    assert "nothing-here" in e.value.file
    assert isinstance(e.value, ValueError)


@pytest.mark.parametrize("settings,name", [
    ({"north": "sun"}, "north"),
    ({"placement": "bag"}, "placement"),
    ({"palm_axis_prior": 1.5}, "palm_axis_prior"),
    ({"palm_turn_lead": -0.1}, "palm_turn_lead"),
    ({"north_spread": 200}, "north_spread"),
    ({"lat": 91, "lon": 0}, "lat"),
    ({"lat": 45.0}, "lon"),
    ({"date": "June"}, "date"),
    ({"smooth": "yes"}, "smooth"),
    ({"columns": "t=1"}, "columns"),
    ({"nort": "robust"}, "nort"),
])
def test_bad_settings_raise_value_error_with_the_name(settings, name):
    for call in (lambda: walkcompass.run(SAMPLE, **settings),
                 lambda: walkcompass.batch([SAMPLE], **settings)):
        with pytest.raises(walkcompass.SettingError) as e:
            call()
        assert e.value.name == name
        assert isinstance(e.value, ValueError) and name in str(e.value)


def test_streaming_refuses_offline_settings():
    with pytest.raises(walkcompass.SettingError) as e:
        walkcompass.Estimator(smooth=True)
    assert e.value.name == "smooth"
    with pytest.raises(walkcompass.SettingError):
        walkcompass.Estimator(north="nowhere")
