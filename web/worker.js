// The page's GA worker (src/app/page_worker.rs): the same module as the page. Without a
// window its start function runs the GA's worker loop instead of the studio, so the GA
// evolves on a core of its own while the page draws.
import init from "./hexevo.js";
init();
