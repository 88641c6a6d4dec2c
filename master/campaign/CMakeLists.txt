# campaign: many seeds of several configurations: the statistics across
# seeds and the campaign's report.
add_library(molecube_campaign STATIC campaign_report.cc seed_statistics.cc)
target_link_libraries(molecube_campaign PUBLIC molecube_store)
