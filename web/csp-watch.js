// Loaded first, before anything else on the page: collects Content-Security-Policy violations
// in window.idlabCspViolations ("directive blocked-uri" each), so that the tests, and anyone
// curious, can see that the page runs under its policy without one.
window.idlabCspViolations = [];
document.addEventListener("securitypolicyviolation", (e) => {
  window.idlabCspViolations.push(`${e.violatedDirective} ${e.blockedURI || "inline"}`);
});
