"""Optional, polite fetching of product pages (tests never fetch; they use saved pages).

Polite means: robots.txt is read (``urllib.robotparser``) and obeyed, including its
Crawl-delay; requests to one host are spaced by at least ``delay_s``; every request names
graspkit in its User-Agent; every request has a timeout and a size cap. A page that robots.txt
forbids, or whose robots.txt cannot be read, is not fetched (ScrapeError says why).
"""

from __future__ import annotations

import time
import urllib.error
import urllib.request
import urllib.robotparser
from collections.abc import Callable
from dataclasses import dataclass
from urllib.parse import urlsplit

from .. import __version__
from .result import ScrapeError

USER_AGENT = f"graspkit/{__version__} (research knowledge-base scraper; obeys robots.txt)"

HTML_TYPES = ("text/html", "application/xhtml+xml")


@dataclass(frozen=True)
class Response:
    """What a fetch returns: the final URL, the body (bytes, at most max_bytes) and its charset."""

    url: str
    body: bytes
    charset: str | None


def _urlopen(request: urllib.request.Request, timeout: float):
    return urllib.request.urlopen(request, timeout=timeout)  # noqa: S310 - the scheme is checked first


class FetchSettingError(ScrapeError, ValueError):
    """A fetcher setting is out of range (a ValueError too, as configuration errors were)."""


class PoliteFetcher:
    """Fetch pages one at a time, obeying robots.txt and a per-host delay.

    opener(request, timeout) -> a response with .read(n), .headers, .geturl(), .status: the
    transport (urllib by default; tests inject a fake). clock/sleep: for the rate limit.
    """

    def __init__(self, user_agent: str = USER_AGENT, delay_s: float = 2.0, timeout_s: float = 10.0,
                 max_bytes: int = 5_000_000, opener: Callable | None = None,
                 clock: Callable[[], float] = time.monotonic, sleep: Callable[[float], None] = time.sleep):
        # written so that NaN fails too: a NaN delay would silently disable the rate limit
        if not 0 <= delay_s < float("inf"):
            raise FetchSettingError(f"delay_s must be a finite number >= 0, got {delay_s!r}")
        if not 0 < timeout_s < float("inf"):
            raise FetchSettingError(f"timeout_s must be a finite number > 0, got {timeout_s!r}")
        if not max_bytes > 0:
            raise FetchSettingError(f"max_bytes must be > 0, got {max_bytes!r}")
        self.user_agent, self.delay_s, self.timeout_s, self.max_bytes = user_agent, delay_s, timeout_s, max_bytes
        self._open = opener or _urlopen
        self._clock, self._sleep = clock, sleep
        self._robots: dict[str, urllib.robotparser.RobotFileParser] = {}
        self._last: dict[str, float] = {}

    def _request(self, url: str) -> urllib.request.Request:
        return urllib.request.Request(url, headers={"User-Agent": self.user_agent,
                                                    "Accept": "text/html,application/xhtml+xml"})

    def _wait(self, host: str, robots: urllib.robotparser.RobotFileParser | None) -> None:
        delay = self.delay_s
        if robots is not None:
            delay = max(delay, float(robots.crawl_delay(self.user_agent) or 0))
        if host in self._last:
            remaining = self._last[host] + delay - self._clock()
            if remaining > 0:
                self._sleep(remaining)
        self._last[host] = self._clock()

    def robots(self, url: str) -> urllib.robotparser.RobotFileParser:
        """The robots.txt rules of a URL's site (read once per site)."""
        parts = urlsplit(url)
        origin = f"{parts.scheme}://{parts.netloc}"
        if origin in self._robots:
            return self._robots[origin]
        rules = urllib.robotparser.RobotFileParser(origin + "/robots.txt")
        self._wait(parts.netloc, None)
        try:
            with self._open(self._request(origin + "/robots.txt"), self.timeout_s) as resp:
                rules.parse(resp.read(500_000).decode("utf-8", errors="replace").splitlines())
        except urllib.error.HTTPError as exc:
            if exc.code in (401, 403):
                rules.disallow_all = True
            elif 400 <= exc.code < 500:
                rules.allow_all = True  # no robots.txt: everything is allowed
            else:
                raise ScrapeError(f"{url}: robots.txt could not be read (HTTP {exc.code}); not fetching") from None
        except (urllib.error.URLError, OSError, ValueError) as exc:
            raise ScrapeError(f"{url}: robots.txt could not be read ({exc}); not fetching") from None
        self._robots[origin] = rules
        return rules

    def fetch(self, url: str) -> Response:
        """Fetch one page. Raises ScrapeError if it is not http(s), robots.txt forbids it, or the
        request fails."""
        try:
            parts = urlsplit(url)
        except ValueError as exc:
            raise ScrapeError(f"{url}: not a valid URL ({exc})") from None
        if parts.scheme not in ("http", "https") or not parts.netloc:
            raise ScrapeError(f"{url}: only http and https URLs can be fetched")
        rules = self.robots(url)
        if not rules.can_fetch(self.user_agent, url):
            raise ScrapeError(f"{url}: robots.txt does not allow {self.user_agent.split()[0]} to fetch this page")
        self._wait(parts.netloc, rules)
        try:
            with self._open(self._request(url), self.timeout_s) as resp:
                ctype = resp.headers.get_content_type() if hasattr(resp.headers, "get_content_type") else "text/html"
                if ctype not in HTML_TYPES:
                    raise ScrapeError(f"{url}: not an HTML page (Content-Type {ctype})")
                body = resp.read(self.max_bytes + 1)
                charset = resp.headers.get_content_charset() if hasattr(resp.headers, "get_content_charset") else None
                final = resp.geturl() if hasattr(resp, "geturl") else url
        except urllib.error.HTTPError as exc:
            raise ScrapeError(f"{url}: HTTP {exc.code} {exc.reason}") from None
        except (urllib.error.URLError, OSError, ValueError) as exc:
            raise ScrapeError(f"{url}: could not be fetched ({exc})") from None
        if len(body) > self.max_bytes:
            raise ScrapeError(f"{url}: larger than {self.max_bytes} bytes; not scraped")
        return Response(final, body, charset)


_DEFAULT: PoliteFetcher | None = None


def default_fetcher() -> PoliteFetcher:
    """One fetcher per process, so the per-host delay holds across calls."""
    global _DEFAULT
    if _DEFAULT is None:
        _DEFAULT = PoliteFetcher()
    return _DEFAULT


def is_url(page: str) -> bool:
    """Whether a page is given as a URL ("scheme://..."), not a file path; only http(s) is fetched."""
    text = str(page)
    try:
        scheme = urlsplit(text).scheme
    except ValueError:  # malformed, but meant as a URL: fetch() says what is wrong with it
        scheme = text.partition("://")[0]
    return bool(scheme) and len(scheme) > 1 and "://" in text
