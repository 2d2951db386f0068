# openapi-python-client settings for the SPAT client (see generate.sh).
project_name_override: spat-client
package_name_override: spat_client
post_hooks: []
# NDJSON bodies (imports, a robot history bulk upload) are raw bytes to the client: one
# JSON value per line.
content_type_overrides:
  application/x-ndjson: application/octet-stream
