# The run store (SQLite) and the reports built from it.
find_package(SQLite3 REQUIRED)  # libsqlite3-dev
add_library(molecube_store STATIC archive_report.cc migrations.cc report.cc report_images.cc run_creatures.cc
            run_store.cc run_tables.cc sqlite.cc store_writer.cc)
target_link_libraries(molecube_store PUBLIC molecube_evolution molecube_codec SQLite::SQLite3)
