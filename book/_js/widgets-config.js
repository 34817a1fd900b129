// Loaded on pages with saved widget states, after RequireJS and before the
// widget manager (see nb_ipywidgets_js in _config.yml).
(function () {
  // 1. Where RequireJS finds the Jupyter widget modules: the widget manager
  //    vendored into this site (_static/vendor/npm/), whatever the depth of the
  //    page. The modules take their public path (fonts) from this location.
  var here = document.currentScript.src;
  var vendor = here.slice(0, here.lastIndexOf("/") + 1) + "vendor/npm/";
  window.requirejs.config({ paths: { "@jupyter-widgets": vendor + "@jupyter-widgets" } });

  // 2. The widget manager typesets labels through MathJax 2's MathJax.Hub.Queue;
  //    the book uses MathJax 3. Bridge the call: queue the elements until MathJax
  //    has started, then typeset them with MathJax 3.
  var config = window.MathJax || (window.MathJax = {});
  var pending = [];
  function element(job) {
    return job && job[2] && job[2].nodeType === 1 ? job[2] : null;
  }
  config.Hub = {
    Queue: function (job) {
      if (element(job)) pending.push(element(job));
    },
  };
  config.startup = config.startup || {};
  var ready = config.startup.ready;
  config.startup.ready = function () {
    if (ready) ready();
    else window.MathJax.startup.defaultReady();
    var mathjax = window.MathJax;
    mathjax.Hub = {
      Queue: function (job) {
        if (element(job)) mathjax.startup.promise.then(function () {
          return mathjax.typesetPromise([element(job)]);
        });
      },
    };
    if (pending.length) mathjax.startup.promise.then(function () {
      return mathjax.typesetPromise(pending);
    });
  };
})();
