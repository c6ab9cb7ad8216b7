# Fails when a bundle holds "</script" (any case) or "<!--": inlined in the
# page's <script> element the first would end it early and the second can
# keep its own </script> from ending it. FILES: paths joined by |.
string(REPLACE "|" ";" files "${FILES}")
foreach(f IN LISTS files)
  file(READ "${f}" content)
  string(TOLOWER "${content}" content)
  foreach(bad "</script" "<!--")
    string(FIND "${content}" "${bad}" at)
    if(NOT at EQUAL -1)
      message(FATAL_ERROR "${f}: holds ${bad} at byte ${at}; it cannot be inlined in the replay page")
    endif()
  endforeach()
endforeach()
