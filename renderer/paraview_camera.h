// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// ParaView's camera, so that a view set up there can be rendered here: the position, focal point,
// view-up and view angle its Python shell prints (`GetActiveCamera()`), given as text, or the
// `.pvcc` file its "Save Camera" writes (XML: CameraPosition, CameraFocalPoint, CameraViewUp,
// CameraViewAngle, CameraParallelScale, CameraParallelProjection properties of a RenderView proxy).
#pragma once

#include <filesystem>
#include <string>

#include "renderer/camera.h"

namespace pvr {

// "PX,PY,PZ;FX,FY,FZ;UX,UY,UZ[;VIEW_ANGLE]" (ParaView's default view angle, 30 degrees, when left
// out). Throws CameraError naming the part that is wrong.
LookAt parseLookAt(const std::string& text);

// A ParaView camera file. Throws CameraError naming the file and the property.
LookAt readPvcc(const std::filesystem::path& path);

// What a user gives for a camera: a path ending in .pvcc (any case) is read as a file, anything
// else parsed as the text form.
LookAt cameraFromUser(const std::string& text_or_file);

}  // namespace pvr
