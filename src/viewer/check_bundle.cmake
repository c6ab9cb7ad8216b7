# Fails when a bundle holds "</script" (any case): inlined in the page's
# <script> element it would end the element early. FILES: paths joined by |.
string(REPLACE "|" ";" files "${FILES}")
foreach(f IN LISTS files)
  file(READ "${f}" content)
  string(TOLOWER "${content}" content)
  string(FIND "${content}" "</script" at)
  if(NOT at EQUAL -1)
    message(FATAL_ERROR "${f}: holds </script at byte ${at}; it cannot be inlined in the replay page")
  endif()
endforeach()
