#pragma once
// The dashboard's only script and style sheet, served by the binary at /static/ (nothing is
// loaded from elsewhere: the dashboard works offline).
//
// live.js: every page names a token URL in <body data-live-token>. The script long-polls it
// (?since=TOKEN&wait=10000: the server answers as soon as the study changes, or after 10 s),
// pausing half a second between polls; when the token changes it fetches the page's own URL
// again and copies the inner HTML
// of each element marked data-live (matched by id) into the page. Only those elements change:
// the scroll position, the filter form and anything typed in it stay as they are. Without the
// script the pages are complete, they just do not update.

#include <string_view>

namespace slamtune::serve {

inline constexpr std::string_view kLiveScript = R"js('use strict';
(() => {
  const url = document.body.dataset.liveToken;
  if (!url) return;
  const status = document.getElementById('live-status');
  let token = null;
  let refreshes = 0;
  const say = (text) => { if (status) status.textContent = text; };
  async function refresh() {
    const response = await fetch(location.href, {cache: 'no-store', credentials: 'same-origin'});
    if (!response.ok) return false;
    const fresh = new DOMParser().parseFromString(await response.text(), 'text/html');
    for (const el of document.querySelectorAll('[data-live]')) {
      const next = fresh.getElementById(el.id);
      if (next && next.innerHTML !== el.innerHTML) el.innerHTML = next.innerHTML;
    }
    // How many live updates this page took in (tests read it, people can ignore it).
    document.body.dataset.liveRefreshes = String(++refreshes);
    return true;
  }
  async function poll() {
    try {
      const wait = token === null ? '' : '?since=' + encodeURIComponent(token) + '&wait=10000';
      const response = await fetch(url + wait, {cache: 'no-store', credentials: 'same-origin'});
      if (response.ok) {
        const next = (await response.json()).token;
        if (token !== null && next !== token) await refresh();
        token = next;
        say('live, updated ' + new Date().toLocaleTimeString());
      } else {
        say('not updating: the server answered ' + response.status);
      }
    } catch (error) {
      say('not updating: the server cannot be reached');
    }
    setTimeout(poll, 500);
  }
  poll();
})();
)js";

inline constexpr std::string_view kDashboardStyle = R"css(
header.top{display:flex;gap:1.5em;align-items:baseline;border-bottom:3px solid #2b6cb0;margin-bottom:1em}
header.top h1{border:none;margin:.3em 0}
#live-status{color:#777;font-size:12px;margin-left:auto}
.bar{display:inline-block;width:180px;height:12px;background:#e2e8f0;border:1px solid #bbb;vertical-align:middle}
.bar span{display:block;height:100%;background:#2b6cb0}
.bar span.failed{background:#c53030}
form.inline{display:inline-flex;gap:.6em;flex-wrap:wrap;align-items:center;margin:.5em 0}
.pages a,.pages span{margin-right:.6em}
pre.tail{background:#f7f7f7;border:1px solid #ddd;padding:.5em;max-height:20em;overflow:auto;white-space:pre-wrap}
td.text{text-align:left}
.muted{color:#777}
.run{border-top:1px solid #ccc;margin-top:1em}
figure.top-view svg{max-width:560px;height:auto}
)css";

}  // namespace slamtune::serve
