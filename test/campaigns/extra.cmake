# test_campaigns extras: when Debian's chromium is installed, a headless-browser check of the
# campaign report (tools/check-campaign-report.sh) on the synthetic campaign that test_campaigns
# writes to build/test-campaign-report/report.html. One command, so the page is always fresh.
if(TARGET test_campaigns)
  find_program(RAILCOSIM_CHROMIUM NAMES chromium chromium-browser)
  if(RAILCOSIM_CHROMIUM)
    add_test(NAME campaign_report_renders_in_headless_chromium
      COMMAND sh -c "$<TARGET_FILE:test_campaigns> --gtest_filter=CampaignReport.WritesTheSyntheticReportForTheBrowserCheck > /dev/null && ${PROJECT_SOURCE_DIR}/tools/check-campaign-report.sh ${PROJECT_BINARY_DIR}/test-campaign-report/report.html 8")
    set_tests_properties(campaign_report_renders_in_headless_chromium PROPERTIES TIMEOUT 300)
  endif()
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/campaigns/cli.cmake)
