// The OpenAPI 3.1 description of the REST API: server/openapi.json, compiled in (CMake
// generates openapi_document.cpp from it), served at GET /api/openapi.json.
#pragma once

namespace flexmbd::server {

// The document's JSON text, as in server/openapi.json.
const char* openApiDocument();

}  // namespace flexmbd::server
