# openapi-python-client settings for the SPAT client (see generate.sh).
project_name_override: spat-client
package_name_override: spat_client
post_hooks: []
