#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "support/jack_server.h"
#include "runtime/audio/device_error.h"
#include "runtime/audio/devices.h"
#include "runtime/audio/library_logs.h"

using namespace jali::audio;

namespace {

std::vector<DeviceInfo> sample_devices() {
  auto dev = [](int index, std::string name, std::string api, int in, int out, bool def) {
    DeviceInfo d;
    d.backend = AudioBackend::PortAudio;
    d.index = index;
    d.name = std::move(name);
    d.host_api = std::move(api);
    d.input_channels = in;
    d.output_channels = out;
    d.default_sample_rate = 48000;
    d.is_default_input = def;
    d.backend_id = index;
    return d;
  };
  return {dev(0, "HDA Intel PCH: ALC257 Analog (hw:0,0)", "ALSA", 2, 2, false),
          dev(1, "HDMI 0", "ALSA", 0, 8, false),
          dev(2, "USB Mic: Audio (hw:1,0)", "ALSA", 1, 0, false),
          dev(3, "default", "ALSA", 32, 32, true),
          dev(4, "system", "JACK Audio Connection Kit", 2, 2, false)};
}

}  // namespace

TEST_CASE("backends parse by name", "[audio][devices]") {
  CHECK(parse_backend("portaudio") == AudioBackend::PortAudio);
  CHECK(parse_backend("RtAudio") == AudioBackend::RtAudio);
  CHECK(to_string(AudioBackend::PortAudio) == "portaudio");
  CHECK(to_string(AudioBackend::RtAudio) == "rtaudio");
  CHECK_THROWS_WITH(parse_backend("jack"), Catch::Contains("portaudio or rtaudio"));
}

TEST_CASE("input devices are found by default, index, exact name, api/name or unique substring",
          "[audio][devices]") {
  const auto devices = sample_devices();
  CHECK(find_input_device(devices, "").index == 3);     // the default input
  CHECK(find_input_device(devices, "2").index == 2);
  CHECK(find_input_device(devices, "system").index == 4);
  CHECK(find_input_device(devices, "JACK Audio Connection Kit: system").index == 4);
  CHECK(find_input_device(devices, "JACK Audio Connection Kit/system").index == 4);
  CHECK(find_input_device(devices, "usb mic").index == 2);  // case-insensitive substring
}

TEST_CASE("a device that cannot be used is refused with the list of inputs", "[audio][devices]") {
  const auto devices = sample_devices();
  CHECK_THROWS_WITH(find_input_device(devices, "1"), Catch::Contains("has no input channels") &&
                                                         Catch::Contains("'USB Mic: Audio (hw:1,0)'"));
  CHECK_THROWS_WITH(find_input_device(devices, "9"), Catch::Contains("no device with index 9"));
  CHECK_THROWS_WITH(find_input_device(devices, "hw:"), Catch::Contains("several input devices match 'hw:'"));
  CHECK_THROWS_WITH(find_input_device(devices, "webcam"),
                    Catch::Contains("no input device matches 'webcam'") && Catch::Contains("[4] 'system'"));
  CHECK_THROWS_AS(find_input_device(devices, "HDMI 0"), DeviceError);  // output only
  // No microphone at all: the message says so (what `jali live` prints).
  std::vector<DeviceInfo> outputs_only = {devices[1]};
  CHECK_THROWS_WITH(find_input_device(outputs_only, ""), Catch::Contains("no input devices were found"));
  CHECK_THROWS_WITH(find_input_device({}, "mic"), Catch::Contains("no input devices were found"));
}

TEST_CASE("device descriptions name index, name, api, channels and rate", "[audio][devices]") {
  const std::string text = describe_devices(sample_devices());
  CHECK_THAT(text, Catch::Contains("  [4] system (JACK Audio Connection Kit) - 2 in, 2 out, 48000 Hz\n"));
  CHECK_THAT(text, Catch::Contains("[3] default (ALSA) - 32 in, 32 out, 48000 Hz [default input]"));
}

TEST_CASE("both backends list the JACK server's capture device", "[audio][devices][jack]") {
  if (jali::test::skip_without_jack()) return;
  for (const AudioBackend backend : {AudioBackend::PortAudio, AudioBackend::RtAudio}) {
    INFO("backend " << to_string(backend));
    const std::vector<DeviceInfo> devices = list_devices(backend);
    const DeviceInfo jack = find_input_device(devices, "system");
    CHECK(jack.input_channels >= 1);
    CHECK(jack.default_sample_rate == 48000);  // the dummy server's rate
    CHECK(jack.backend == backend);
    for (std::size_t i = 0; i < devices.size(); ++i) CHECK(devices[i].index == static_cast<int>(i));
  }
}

TEST_CASE("listing without a sound server does not throw", "[audio][devices]") {
  // Whatever the machine has, listing returns (possibly empty) and never throws for "no devices".
  CHECK_NOTHROW(list_devices(AudioBackend::RtAudio));
  CHECK_NOTHROW(list_devices(AudioBackend::PortAudio));
}

TEST_CASE("opening a device that does not exist names the backend and the devices found",
          "[audio][devices]") {
  for (const AudioBackend backend : {AudioBackend::PortAudio, AudioBackend::RtAudio}) {
    CaptureConfig cfg;
    cfg.device = "jali-no-such-device";
    try {
      open_capture(backend, cfg);
      FAIL("open_capture accepted a device that does not exist");
    } catch (const DeviceError& e) {
      const std::string msg = e.what();
      INFO(msg);
      CHECK_THAT(msg, Catch::StartsWith(std::string(to_string(backend)) + ": no input device matches "
                                                                          "'jali-no-such-device'; "));
      if (jali::test::jack_server_running()) CHECK_THAT(msg, Catch::Contains("'system'"));
    }
  }
}
