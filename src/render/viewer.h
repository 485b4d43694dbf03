// viewer.html: a page that shows scene.glb in 3D with three.js, orbit controls and labels,
// and opens from disk with no network.
//
// Browsers refuse ES-module imports and fetch() of file:// URLs, so the page (1) embeds
// the glb as base64 and parses it in memory, and (2) loads three.js as one classic
// script, holistic-three.js, copied next to the page. That file is three.js with its
// GLTFLoader, OrbitControls and CSS2DRenderer bundled by scripts/install-web-deps from
// the npm packages in web/ (web/dist/holistic-three.js).
//
// The page sets document.body.dataset.loaded to "true" and its title to start with
// "[loaded]" once the scene has been drawn, or to "error" (title "[error]") with a
// message on the page when it cannot be (no bundle, no WebGL, a bad glb).
#pragma once

#include <string>

namespace holistic::render {

inline constexpr const char* kThreeBundleName = "holistic-three.js";

// The page for the glb bytes; `title` names the scene (e.g. its file name).
std::string viewer_html(const std::string& glb_bytes, const std::string& title);

// The bundle to copy next to the page: $HOLISTIC_WEB_DIR/dist/holistic-three.js when that
// variable is set, else the source tree's web/dist/holistic-three.js. Empty when absent.
std::string find_three_bundle();

// Standard base64 (RFC 4648, with padding).
std::string base64(const std::string& bytes);

}  // namespace holistic::render
